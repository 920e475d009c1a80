#!/usr/bin/env python3
"""
Sustained rate of the whole pipeline, and how many bearings one machine carries.

Every bearing set is three processes on one leased loopback domain, under its own
namespace ``/bench/b<i>``: ``simulator`` (SKF 6204, 1500 rpm, real time,
``sample_rate_hz`` as asked), ``features`` (10 s windows) and ``health``. This process
subscribes to each set's ``bearing/indices`` and ``bearing/health`` (a few messages per
window, not the samples) and reads the rest from /proc and the nodes' own log lines:

* published: the simulator's final ``stats:`` line at shutdown; before it is stopped it is
  paused (``realtime_factor`` 1e-9 through its parameter service) and the samples in flight
  get ``DRAIN_S`` to arrive. Its periodic lines in the measured span give the worst lag of
  the newest stamp behind the clock and the rate it achieved;
* received / missing: the feature node's shutdown line (samples taken in, samples missing
  inside the stream judged from the stamps) — the intake loss;
* windows: the index vectors received and their status (a lost sample makes a GAP);
* CPU per process: utime + stime from /proc/<pid>/stat over the measured span, as a
  fraction of one core; memory: VmRSS (and the peak VmHWM) at the end;
* latency of each window: health message receive time minus the window's
  ``window_end_s`` (the stamp of its last sample on the simulator's clock = wall clock
  without sim time), split into feature node (indices receive time) and health node.

A set "carries" the rate when no sample is missing inside the stream or undelivered at the
end (published after the subscription matched minus received, ± 5 ms of samples: the
start is found from log times), every window is OK,
as many health messages as windows arrived, and the simulator's lag stayed below
``MAX_LAG_S``. Nothing is asserted; this is a benchmark, run by ``bench/run_all.py``.

Run: ``python bench/pipeline.py --out /tmp/pipeline.json [--quick]`` (needs the built
workspace sourced: ``. install/setup.bash``).
"""
import argparse
import json
from pathlib import Path
import re
import sys
import tempfile
import threading
import time

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
for _pkg in ('bearing_msgs_py', 'bearing_sim', 'bearing_features', 'bearing_health'):
    sys.path.insert(0, str(ROOT / 'src' / _pkg))

from common import cpu_seconds, machine, rss_mb, stats, write_json  # noqa: E402

MAX_LAG_S = 0.5            # simulator behind the clock by more than this: not real time
DRAIN_S = 5.0              # after pausing the simulators, time for the samples in flight to arrive
STARTUP_TIMEOUT_S = 300.0  # a loaded 2-core machine starting 24 processes is slow
SIM_STATS = re.compile(r'\[(\d+\.\d+)\] \[[^\]]*\]: stats: published (\d+) samples in ([\d.]+) s '
                       r'of clock, expected (\d+) at ([\d.e+]+) Hz, lag (-?[\d.]+) ms')
FEAT_END = re.compile(r'features: (\d+) samples received, (\d+) missing inside the stream \(stamp '
                      r'gaps\), stamps ([\d.]+) to ([\d.]+) s')


class Watcher:
    """Subscribe to bearing/indices and bearing/health of each namespace; record receive times."""

    def __init__(self, domain_id, namespaces):
        from bearing_msgs_py import qos, topics
        from bearing_msgs_py.convert import level_to_int, msg_to_indices
        from diagnostic_msgs.msg import DiagnosticStatus
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from std_msgs.msg import Float64MultiArray
        self._rclpy = rclpy
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node('bench_watcher', context=self.context)
        self.lock = threading.Lock()
        # (rx_s, window_end_s, status, sample_rate_hz)
        self.indices = {ns: [] for ns in namespaces}
        self.health = {ns: [] for ns in namespaces}    # (rx_s, level, message)
        for ns in namespaces:
            def on_idx(m, ns=ns):
                t = time.time()
                d = msg_to_indices(m)
                with self.lock:
                    self.indices[ns].append(
                        (t, d['window_end_s'], int(d['status']), d['sample_rate_hz']))

            def on_health(m, ns=ns):
                t = time.time()
                with self.lock:
                    self.health[ns].append((t, level_to_int(m.level), m.message))
            self.node.create_subscription(
                Float64MultiArray, f'{ns}/{topics.INDICES}', on_idx, qos.INDICES_QOS)
            self.node.create_subscription(
                DiagnosticStatus, f'{ns}/{topics.HEALTH}', on_health, qos.HEALTH_QOS)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self):
        while not self._stop.is_set() and self.context.ok():
            self.executor.spin_once(timeout_sec=0.1)

    def pause_simulators(self, namespaces, timeout=10.0):
        """
        Pause the simulators.

        Set each simulator's realtime_factor to 1e-9: it stops publishing, its writer stays alive,
        so samples still in flight reach the feature node. Returns the namespaces that accepted.
        """
        from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
        from rcl_interfaces.srv import SetParameters
        futures = {}
        for ns in namespaces:
            cli = self.node.create_client(SetParameters, f'{ns}/simulator/set_parameters')
            if not cli.wait_for_service(timeout_sec=timeout):
                continue
            req = SetParameters.Request(parameters=[Parameter(
                name='realtime_factor',
                value=ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=1e-9))])
            futures[ns] = cli.call_async(req)
        end = time.monotonic() + timeout
        while time.monotonic() < end and not all(f.done() for f in futures.values()):
            time.sleep(0.05)
        return [ns for ns, f in futures.items()
                if f.done() and f.result() and f.result().results[0].successful]

    def snapshot(self):
        with self.lock:
            return ({k: list(v) for k, v in self.indices.items()},
                    {k: list(v) for k, v in self.health.items()})

    def close(self):
        self._stop.set()
        self._thread.join(timeout=5)
        self.executor.shutdown()
        self.node.destroy_node()
        self._rclpy.try_shutdown(context=self.context)


def _ros_args(params, ns):
    out = ['--ros-args']
    for k, v in params.items():
        out += ['-p', f'{k}:={v}']
    return out + ['-r', f'__ns:={ns}']


def _last(regex, text):
    found = regex.findall(text)
    return found[-1] if found else None


def _proc_end(p):
    try:
        return {'rss_mb': rss_mb(p.pid), 'peak_rss_mb': rss_mb(p.pid, 'VmHWM')}
    except OSError:
        return {'rss_mb': None, 'peak_rss_mb': None}


class _Share:
    """One bearing's part of a process that serves many (``--bearings``): its log lines."""

    def __init__(self, proc, ns):
        self.proc_of_all = proc
        self.pid = proc.pid
        self._tag = '[' + ns.strip('/').replace('/', '.') + '.'

    def output(self):
        return '\n'.join(line for line in self.proc_of_all.output().splitlines()
                         if self._tag in line)

    def stop(self):
        """Stop nothing: the process is stopped once, by its owner."""


def start_shared(env, namespaces, package, executable, params, tmpdir):
    """Start one ``executable --bearings ...`` process with ``params`` for every bearing."""
    from bearing_msgs_py.rosenv import NodeProcess
    path = Path(tmpdir) / f'{executable}.yaml'
    path.write_text(json.dumps({'/**': {'ros__parameters': params}}))    # JSON is YAML
    return NodeProcess(package, executable, env=env, args=[
        '--bearings', *[ns.lstrip('/') for ns in namespaces], '--ros-args', '--params-file',
        str(path)])


def wait_count(proc, text, n, what):
    """Wait until ``text`` is in ``proc``'s output ``n`` times (one per bearing started)."""
    end = time.monotonic() + STARTUP_TIMEOUT_S
    while proc.output().count(text) < n and proc.alive() and time.monotonic() < end:
        time.sleep(0.2)
    if proc.output().count(text) < n:
        raise RuntimeError(f'{what} did not start {n} bearings:\n{proc.output()[-2000:]}')


def run_sets(n_sets, rate_hz, duration_s, window_s=10.0, compute_threads=0,
             log=lambda s: print(s, flush=True), sim_params=None, feature_params=None,
             per_process=False):
    """
    Run ``n_sets`` bearing sets at ``rate_hz`` for ``duration_s``; return the figures.

    ``sim_params`` / ``feature_params`` are added to the simulators' / feature nodes'
    parameters (e.g. ``{'sample_transport': 'block'}``). With ``per_process`` the sets
    share three processes (``simulator``, ``features`` and ``health`` each with
    ``--bearings``); a set's CPU and memory are then its process's divided by ``n_sets``.
    """
    from bearing_msgs_py.rosenv import DomainLease, isolated_env
    namespaces = [f'/bench/b{i}' for i in range(n_sets)]
    procs = {}                                    # (ns, name) -> NodeProcess
    res = {'n_sets': n_sets, 'sample_rate_hz': rate_hz, 'duration_s': duration_s,
           'window_s': window_s, 'sim_params': sim_params, 'feature_params': feature_params,
           'compute_threads': compute_threads,
           'load_avg_start': None}
    state = tempfile.TemporaryDirectory(prefix='bench_health_')
    lease = DomainLease()
    watcher = None
    shared = {}
    try:
        env = isolated_env(lease.domain_id)
        watcher = Watcher(lease.domain_id, namespaces)
        t_start = time.monotonic()
        start = _run_shared if per_process else _run_separate
        start(procs, shared, env, namespaces, rate_hz, window_s, compute_threads, state.name,
              sim_params, feature_params)
        res['startup_s'] = time.monotonic() - t_start
        time.sleep(1.0)                               # discovery settles; the first batches flow
        res['load_avg_start'] = list(__import__('os').getloadavg())
        share = float(n_sets) if per_process else 1.0
        cpu0 = {k: cpu_seconds(p.pid) / share for k, p in procs.items()}
        w0, t0 = time.monotonic(), time.time()
        time.sleep(duration_s)
        cpu1 = {k: cpu_seconds(p.pid) / share for k, p in procs.items()}
        wall = time.monotonic() - w0
        t1 = time.time()
        mem = {k: {m: (v / share if v is not None else None)
                   for m, v in _proc_end(p).items()} for k, p in procs.items()}
        res['load_avg_end'] = list(__import__('os').getloadavg())
        # let the window that ends just after the span reach the health node
        time.sleep(min(3.0, window_s))
        t_pause = time.time()
        sim_logs_at_pause = {ns: procs[ns, 'simulator'].output() for ns in namespaces}
        res['paused'] = watcher.pause_simulators(namespaces)
        # the feature node takes what is still in flight
        time.sleep(DRAIN_S)
        for ns in namespaces:
            procs[ns, 'simulator'].stop()             # its final stats line: the samples published
        for ns in namespaces:
            procs[ns, 'features'].stop()
            procs[ns, 'health'].stop()
        for name in ('simulator', 'features', 'health'):   # the simulator's last block first
            if name in shared:
                shared[name].stop()
        indices, health = watcher.snapshot()
        res['wall_s'] = wall
        res['sets'] = []
        for ns in namespaces:
            res['sets'].append(_set_figures(ns, procs, cpu0, cpu1, wall, mem, indices[ns],
                                            health[ns], t0, t1, rate_hz, sim_logs_at_pause[ns],
                                            t_pause))
        per_proc = {name: [s['processes'][name]['cpu_cores'] for s in res['sets']]
                    for name in ('simulator', 'features', 'health')}
        res['cpu_cores_total'] = sum(sum(v) for v in per_proc.values())
        res['cpu_cores_per_set'] = stats([s['cpu_cores_set'] for s in res['sets']])
        res['carried'] = all(s['carried'] for s in res['sets'])
        log(f'  {n_sets} set(s) at {rate_hz:g} Hz for {wall:.0f} s: carried {res["carried"]}, '
            f'CPU {res["cpu_cores_total"]:.2f} cores, load {res["load_avg_end"][0]:.2f}; '
            + '; '.join(f'{s["namespace"]}: missing {s["intake_missing"]}, windows '
                        f'{s["windows_ok"]}/{s["windows"]} OK, health {s["health_messages"]}, lag '
                        f'{s["sim_lag_ms"]} ms'
                        for s in res['sets']))
    finally:
        for p in procs.values():
            p.stop()
        for p in shared.values():
            p.stop()
        if watcher is not None:
            watcher.close()
        lease.release()
        state.cleanup()
        from bearing_msgs_py.rosenv import remove_orphan_shm
        remove_orphan_shm()
    return res


def _run_separate(procs, shared, env, namespaces, rate_hz, window_s, compute_threads,
                  state_dir, sim_params, feature_params):
    """Start a simulator, features and health process per bearing into ``procs``."""
    from bearing_msgs_py.rosenv import NodeProcess
    for i, ns in enumerate(namespaces):
        procs[ns, 'health'] = NodeProcess('bearing_health', 'health', env=env, args=_ros_args(
            {'bearing_id': f'b{i}', 'state_dir': state_dir}, ns))
        procs[ns, 'features'] = NodeProcess(
            'bearing_features', 'features', env=env,
            args=_ros_args({'window_s': window_s, 'compute_threads': compute_threads,
                            **(feature_params or {})}, ns))
    for (ns, name), p in procs.items():
        text = "bearing '" if name == 'health' else 'waiting for'
        if not p.wait_for_output(text, timeout=STARTUP_TIMEOUT_S):
            raise RuntimeError(f'{ns} {name} did not start:\n{p.output()[-2000:]}')
    for ns in namespaces:
        procs[ns, 'simulator'] = NodeProcess(
            'bearing_sim', 'simulator', env=env,
            args=_ros_args({'sample_rate_hz': float(rate_hz), 'realtime_factor': 1.0,
                            'speed_rpm': 1500.0, **(sim_params or {})}, ns))
    for ns in namespaces:
        if not procs[ns, 'simulator'].wait_for_output('simulating', timeout=STARTUP_TIMEOUT_S):
            raise RuntimeError(f'{ns} simulator did not start:\n'
                               f'{procs[ns, "simulator"].output()[-2000:]}')


def _run_shared(procs, shared, env, namespaces, rate_hz, window_s, compute_threads, state_dir,
                sim_params, feature_params):
    """
    Start the three ``--bearings`` processes into ``shared``.

    ``procs`` gets each bearing's share of them.
    """
    shared['health'] = start_shared(env, namespaces, 'bearing_health', 'health',
                                    {'state_dir': state_dir}, state_dir)
    shared['features'] = start_shared(env, namespaces, 'bearing_features', 'features', {
        'window_s': window_s, 'compute_threads': compute_threads, **(feature_params or {})},
        state_dir)
    wait_count(shared['health'], 'baseline ', len(namespaces), 'health')
    wait_count(shared['features'], 'waiting for', len(namespaces), 'features')
    shared['simulator'] = start_shared(env, namespaces, 'bearing_sim', 'simulator', {
        'sample_rate_hz': float(rate_hz), 'realtime_factor': 1.0, 'speed_rpm': 1500.0,
        **(sim_params or {})}, state_dir)
    wait_count(shared['simulator'], 'simulating', len(namespaces), 'simulator')
    for ns in namespaces:
        for name, p in shared.items():
            procs[ns, name] = _Share(p, ns)


def _set_figures(ns, procs, cpu0, cpu1, wall, mem, idx, health, t0, t1, rate_hz,
                 sim_log_at_pause, t_pause):
    out = {'namespace': ns, 'processes': {}}
    for name in ('simulator', 'features', 'health'):
        k = (ns, name)
        out['processes'][name] = {'pid': procs[k].pid, 'cpu_s': cpu1[k] - cpu0[k],
                                  'cpu_cores': (cpu1[k] - cpu0[k]) / wall, **mem[k]}
    out['cpu_cores_set'] = sum(p['cpu_cores'] for p in out['processes'].values())
    sim_log = procs[ns, 'simulator'].output()
    feat_log = procs[ns, 'features'].output()
    # the final line (at shutdown): samples published
    st = _last(SIM_STATS, sim_log)
    during = [m for m in SIM_STATS.findall(sim_log_at_pause) if t0 <= float(m[0]) <= t_pause]
    if st:
        out['published'] = int(st[1])
        # the worst lag of the newest stamp behind the clock in the measured span (periodic lines)
        out['sim_lag_ms'] = max(float(m[5]) for m in during) if during else None
        # the rate achieved in wall-clock terms (below sample_rate_hz when the simulator cannot
        # keep up)
        if len(during) >= 2:
            a, b = during[0], during[-1]
            out['publish_rate_hz'] = (int(b[1]) - int(a[1])) / (float(b[2]) - float(a[2]))
        else:
            out['publish_rate_hz'] = None
    else:
        out['published'] = out['sim_lag_ms'] = out['publish_rate_hz'] = None
    fe = _last(FEAT_END, feat_log)
    out['received'] = int(fe[0]) if fe else None
    out['intake_missing'] = int(fe[1]) if fe else None
    # samples the stamps of the received span call for: the loss between first and last received
    # sample
    out['span_expected'] = int(round((float(fe[3]) - float(fe[2])) * rate_hz)) + 1 if fe else None
    out['lost_in_span'] = None if not fe else out['span_expected'] - out['received']
    out['published_minus_received'] = (None if out['published'] is None or out['received'] is None
                                       else out['published'] - out['received'])
    # split: published before the feature node's subscription matched (discovery at start; stamp0 =
    # log time of the final stats line minus its clock span), and not delivered by the end
    out['not_received_at_start'] = out['undelivered_at_end'] = None
    if st and fe:
        stamp0 = float(st[0]) - float(st[2])
        out['not_received_at_start'] = max(0, int(round((float(fe[2]) - stamp0) * rate_hz)))
        out['undelivered_at_end'] = out['published_minus_received'] - out['not_received_at_start']
    # windows: every index vector received; latency for those ending inside the measured span
    out['windows'] = len(idx)
    out['windows_ok'] = sum(1 for w in idx if w[2] == 0)
    out['window_status'] = [w[2] for w in idx]
    h_ok = [h for h in health if h[1] != 3]            # STALE is not a window's answer
    out['health_messages'] = len(h_ok)
    lat_total, lat_feat = [], []
    for w, h in zip(idx, h_ok):                 # both reliable and in order: i-th answers i-th
        if t0 <= w[1] <= t1 + 3.0:
            lat_total.append(h[0] - w[1])
            lat_feat.append(w[0] - w[1])
    out['latency_s'] = stats(lat_total)
    out['latency_features_s'] = stats(lat_feat)
    out['latency_health_s'] = stats([a - b for a, b in zip(lat_total, lat_feat)])
    lag_ok = out['sim_lag_ms'] is not None and out['sim_lag_ms'] < MAX_LAG_S * 1e3
    out['carried'] = bool(out['intake_missing'] == 0 and out['lost_in_span'] == 0
                          and out['undelivered_at_end'] is not None
                          and abs(out['undelivered_at_end']) <= max(2, 0.005 * rate_hz)
                          and out['windows'] > 0 and out['windows_ok'] == out['windows']
                          and out['health_messages'] >= out['windows'] and lag_ok)
    out['logs_tail'] = {name: procs[ns, name].output().splitlines()[-3:]
                        for name in ('simulator', 'features', 'health')}
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--out', type=Path, help='JSON output path')
    ap.add_argument('--quick', action='store_true', help='20 s per run instead of 60 s')
    ap.add_argument('--duration', type=float, default=None,
                    help='measured span per run, s (60; 20 with --quick)')
    ap.add_argument('--rates', type=float, nargs='*', default=[6000.0, 12000.0, 24000.0])
    ap.add_argument('--scale', type=int, nargs='*', default=[1, 2, 4, 6, 8],
                    help='numbers of bearing sets at --scale-rate, tried in order until one is '
                         'not carried')
    ap.add_argument('--scale-rate', type=float, default=6000.0)
    ap.add_argument('--window-s', type=float, default=10.0)
    ap.add_argument('--compute-threads', type=int, default=0,
                    help="features nodes' compute_threads (0 = every core)")
    a = ap.parse_args(argv)
    duration = a.duration or (20.0 if a.quick else 60.0)
    out = {'benchmark': 'pipeline', 'machine': machine(),
           'args': {**vars(a), 'duration': duration}, 'rates': [], 'scale': []}
    print(
        f'pipeline: one set at {a.rates} Hz, then {a.scale} sets at {a.scale_rate:g} Hz, '
        f'{duration:g} s each')

    def attempt(n, rate):
        try:
            return run_sets(n, rate, duration, a.window_s, a.compute_threads)
        except Exception as exc:  # noqa: BLE001 - one failed run is reported, the others still run
            print(f'  {n} set(s) at {rate:g} Hz FAILED: {type(exc).__name__}: {exc}', flush=True)
            return {'n_sets': n, 'sample_rate_hz': rate, 'carried': False,
                    'error': f'{type(exc).__name__}: {exc}'}

    for r in a.rates:
        out['rates'].append(attempt(1, r))
    for n in a.scale:
        reuse = [r for r in out['rates']
                 if n == 1 and r['sample_rate_hz'] == a.scale_rate and 'error' not in r]
        res = reuse[0] if reuse else attempt(n, a.scale_rate)
        out['scale'].append(res)
        if not res['carried']:
            break
    carried = [r['n_sets'] for r in out['scale'] if r['carried']]
    out['max_sets_carried'] = max(carried) if carried else 0
    out['scale_stopped_by'] = ('error' if out['scale'] and 'error' in out['scale'][-1] else
                               'loss' if out['scale'] and not out['scale'][-1]['carried']
                               else 'list exhausted (no loss up to the largest number tried)')
    out['machine']['load_avg_end'] = list(__import__('os').getloadavg())
    if a.out:
        write_json(a.out, out)
        print(f'JSON: {a.out}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
