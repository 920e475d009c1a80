"""
Robustness, bad parameters and files.

* a node started with an out-of-range or mistyped parameter, a malformed params YAML,
  an unknown bearing or a malformed model file exits non-zero with one clear error
  line (rcl adds its own one-line ``[ERROR]`` for a params file it cannot parse),
  never a traceback;
* a refused run-time change leaves the node running with its old value;
* the bearing catalog and model readers name the file and the problem.
"""

from bearing_msgs_py import rosenv
import pytest

BAD_YAML = 'features:\n  ros__parameters:\n    window_s: [1, 2\n'


def _start_fail(pkg, exe, args, env, timeout=90):
    proc = rosenv.NodeProcess(pkg, exe, args=args, env=env)
    try:
        code = proc.proc.wait(timeout=timeout)
    finally:
        proc.stop()
    return code, proc.output()


@pytest.fixture
def files(tmp_path):
    (tmp_path / 'bad.yaml').write_text(BAD_YAML)
    (tmp_path / 'model_bad.json').write_text('{"schema": "bearing_health.model", "anfis": [1, 2')
    (tmp_path / 'model_foreign.json').write_text('{"hello": 1}')
    return tmp_path


CASES = [
    ('bearing_features', 'features', ['-p', 'window_s:=-3.0'], 'window_s out of range'),
    ('bearing_features', 'features', ['-p', 'window_s:=abc'], "expecting type 'DOUBLE'"),
    ('bearing_features', 'features', ['-p', 'bearing:=XYZ 999'], 'unknown bearing'),
    ('bearing_features', 'features', ['-p', 'axis:=q'], 'axis must be'),
    ('bearing_features', 'features', ['--params-file',
     '{d}/bad.yaml'], "Couldn't parse params file"),
    ('bearing_health', 'health', ['-p', 'stale_after_s:=-1.0'], 'stale_after_s out of range'),
    ('bearing_health', 'health', ['-p', 'threshold_mode:=sometimes'],
     "threshold_mode must be one of 'baseline', 'thesis', 'relative'"),
    ('bearing_health', 'health', ['-p', 'model_path:={d}/model_bad.json'], 'error'),
    ('bearing_health', 'health', [
     '-p', 'model_path:={d}/model_foreign.json'], 'not a bearing_health model'),
    ('bearing_health', 'health', ['-p', 'model_path:={d}/absent.json'], 'No such file'),
    ('bearing_health', 'health', ['--params-file', '{d}/bad.yaml'], "Couldn't parse params file"),
    ('bearing_sim', 'simulator', ['-p', 'bearing:=XYZ 999'], 'unknown bearing'),
    ('bearing_sim', 'simulator', ['-p', 'sample_rate_hz:=1e9'], 'sample_rate_hz out of range'),
    ('bearing_sim', 'simulator', ['-p', 'fault:=cracked'], 'fault'),
]


# One case per node and kind runs by default; the rest are slow-marked (each start costs seconds).
FAST_CASES = {0, 4, 7, 11}
PARAMS = [pytest.param(*c, id=f'{c[1]}:{" ".join(c[2])[:40]}',
                       marks=() if i in FAST_CASES else pytest.mark.slow)
          for i, c in enumerate(CASES)]


@pytest.mark.parametrize('pkg,exe,args,words', PARAMS)
def test_bad_start_is_one_clear_error_line_and_a_nonzero_exit(pkg, exe, args, words, files,
                                                              ros_env):
    own = ['-p', f'state_dir:={files}/state'] if exe == 'health' else []
    args = ['--ros-args', *own, *(a.format(d=files) for a in args)]
    code, out = _start_fail(pkg, exe, args, ros_env)
    lines = [ln for ln in out.splitlines() if ln.strip()]
    errors = [ln for ln in lines if ln.startswith(f'{exe}: error:')]
    assert code == 2, out
    assert 'Traceback' not in out, out
    assert len(errors) == 1 and words in errors[0], out
    # at most rcl's own [ERROR] line besides ours
    assert len([ln for ln in lines if not ln.startswith('[INFO]')]) <= 2, out


def _set(monitor, clients, node, name, value):
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient
    if node not in clients:
        clients[node] = AsyncParameterClient(monitor.node, node)
        assert clients[node].wait_for_services(timeout_sec=60), f'no parameter services of {node}'
    client = clients[node]
    param = Parameter(name, value=value)
    result = rosenv.answer(lambda: client.set_parameters([param])).results[0]
    pv = rosenv.answer(lambda: client.get_parameters([name])).values[0]
    now = {1: pv.bool_value, 2: pv.integer_value,
           3: pv.double_value, 4: pv.string_value}.get(pv.type)
    return result.successful, result.reason, now


REFUSED = [
    ('/features', 'window_s', -1.0, 10.0),
    ('/features', 'window_s', float('nan'), 10.0),
    ('/features', 'axis', 'w', 'y'),
    ('/features', 'bearing', 'no such bearing', 'SKF 6204'),
    ('/features', 'speed_rpm', 0.0, 1500.0),
    ('/bearing_health', 'debounce_windows', 0, 3),
    ('/bearing_health', 'stale_after_s', 0.0, 30.0),
    ('/bearing_health', 'threshold_mode', 'loose', 'baseline'),
    ('/bearing_health', 'bearing_id', 'other', ''),                  # read-only
    ('/simulator', 'speed_rpm', -5.0, 1500.0),
    ('/simulator', 'fault', 'cracked', 'none'),
    ('/simulator', 'sample_rate_hz', 50.0, 6000.0),
]


def test_refused_runtime_changes_leave_the_nodes_running_with_their_old_values(tmp_path):
    from pipeline_harness import Pipeline
    with Pipeline() as p:
        p.start('features')
        p.start('health', {'state_dir': str(tmp_path)})
        p.start('simulator', {'sample_rate_hz': 6000.0})
        got, clients = [], {}
        for node, name, bad, old in REFUSED:
            ok, reason, now = _set(p.monitor, clients, node, name, bad)
            got.append((node, name, ok, now))
            assert not ok and reason, (node, name, reason)
            assert now == old, (node, name, now)
        assert all(proc.alive() for proc in p.nodes.values()), p.logs()
        # and a valid change is still taken
        ok, _, now = _set(p.monitor, clients, '/features', 'window_s', 5.0)
        assert ok and now == 5.0


def test_catalog_and_model_readers_name_the_file_and_the_problem(tmp_path):
    from bearing_health.health_model import HealthModel
    from bearing_msgs_py.bearings import load_catalog
    bad = tmp_path / 'bearings.yaml'
    bad.write_text('SKF 6204:\n  kind: [ball\n')
    with pytest.raises(ValueError,
                       match=r'bearing catalog .*bearings.yaml: malformed YAML at line'):
        load_catalog(bad)
    bad.write_text('- just\n- a list\n')
    with pytest.raises(ValueError, match='expected a mapping of bearing name'):
        load_catalog(bad)
    bad.write_text('SKF 6204: 3\n')
    with pytest.raises(ValueError, match='expected a mapping of bearing name'):
        load_catalog(bad)
    model = tmp_path / 'model.json'
    model.write_text('{"hello": 1}')
    with pytest.raises(ValueError, match='not a bearing_health model'):
        HealthModel.load(model)
    model.write_text('{"truncated": ')
    with pytest.raises(ValueError):
        HealthModel.load(model)
