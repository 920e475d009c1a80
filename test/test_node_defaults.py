"""
A node started without a params file behaves as with the installed one.

Each node (simulator, features, health) is started twice, once with no parameter at all
and once with its installed YAML (``--ros-args --params-file``); every parameter of the
two is read back over the parameter services (ListParameters, GetParameters) and must
be equal. A static check compares each YAML with the node's parameter table.
"""

import importlib
import os
from pathlib import Path
import threading

from bearing_msgs_py import rosenv
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
NODES = [('bearing_sim', 'simulator', 'simulator', 'bearing_sim.simulator_node',
          'simulator.yaml'),
         ('bearing_features', 'features', 'features', 'bearing_features.features_node',
          'features.yaml'),
         ('bearing_health', 'health', 'bearing_health', 'bearing_health.health_node',
          'health.yaml')]


def flatten(tree, prefix=''):
    """Read a ``ros__parameters`` mapping as rcl does: nested keys joined with dots."""
    out = {}
    for key, value in tree.items():
        name = f'{prefix}{key}'
        if isinstance(value, dict):
            out.update(flatten(value, name + '.'))
        else:
            out[name] = value
    return out


def installed_yaml(package, filename):
    path = ROOT / 'install' / package / 'share' / package / 'config' / filename
    if not path.is_file():
        pytest.skip(f'{path} not installed (run ./dev build)')
    return path


@pytest.mark.parametrize('package,exe,node,module,filename', NODES, ids=[n[1] for n in NODES])
def test_yaml_sets_every_table_default_to_its_value(package, exe, node, module, filename):
    table = importlib.import_module(module).PARAMS
    source = ROOT / 'src' / package / 'config' / filename
    values = flatten(yaml.safe_load(source.read_text())['/**']['ros__parameters'])
    defaults = {p.name: p.default for p in table}
    undeclared = set(values) - set(defaults)
    assert not undeclared, f'{filename} sets undeclared {undeclared}'
    # the only default a file cannot state is a path under the user's home
    assert set(defaults) - set(values) <= {'state_dir'}, set(defaults) - set(values)
    assert {k: defaults[k] for k in values} == values


def _parameters(client_node, target):
    from rclpy.parameter import parameter_value_to_python
    from rclpy.parameter_client import AsyncParameterClient
    client = AsyncParameterClient(client_node, target)
    assert client.wait_for_services(timeout_sec=60), f'no parameter services of {target}'

    names = sorted(rosenv.answer(lambda: client.list_parameters([], 0)).result.names)
    values = rosenv.answer(lambda: client.get_parameters(names)).values
    return {n: parameter_value_to_python(v) for n, v in zip(names, values)}


@pytest.mark.parametrize('package,exe,node,module,filename', NODES, ids=[n[1] for n in NODES])
def test_node_without_parameters_equals_node_with_installed_yaml(
        package, exe, node, module, filename, tmp_path):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    cfg = installed_yaml(package, filename)
    with rosenv.DomainLease() as lease:
        # one HOME for both, so a default under the home folder is the same path
        env = rosenv.isolated_env(lease.domain_id, extra={'HOME': str(tmp_path)})
        bare = rosenv.NodeProcess(package, exe, env=env,
                                  args=['--ros-args', '-r', '__ns:=/bare'])
        with_yaml = rosenv.NodeProcess(package, exe, env=env, args=[
            '--ros-args', '-r', '__ns:=/yaml', '--params-file', str(cfg)])
        os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
        ctx = rclpy.Context()
        rclpy.init(context=ctx, domain_id=lease.domain_id)
        probe = rclpy.create_node('defaults_probe', context=ctx)
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(probe)
        stop = threading.Event()

        def spin_until_stopped():
            while not stop.is_set():
                ex.spin_once(timeout_sec=0.05)

        spin = threading.Thread(target=spin_until_stopped, daemon=True)
        spin.start()
        try:
            got_bare = _parameters(probe, f'/bare/{node}')
            got_yaml = _parameters(probe, f'/yaml/{node}')
        finally:
            stop.set()
            spin.join()
            ex.shutdown()
            probe.destroy_node()
            rclpy.try_shutdown(context=ctx)
            bare.stop()
            with_yaml.stop()
    assert got_bare == got_yaml, {k: (got_bare.get(k), got_yaml.get(k))
                                  for k in set(got_bare) | set(got_yaml)
                                  if got_bare.get(k) != got_yaml.get(k)}
    # and the table is what the node declares
    table = importlib.import_module(module).PARAMS
    assert {p.name for p in table} <= set(got_bare)
