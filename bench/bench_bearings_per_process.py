#!/usr/bin/env python3
"""
Memory of many bearings per process: one feature and one health process serving N bearings.

For each N of ``--counts`` this starts ``features --bearings /bench/b0 ...`` and
``health --bearings ...`` (one process each, on a leased loopback domain) and reads their
memory from /proc twice:

* idle: every node built, the kernels compiled, no sample yet;
* fed: after every bearing got ``window_s`` + 1 s of samples at ``--rate`` (published
  from this process, paced to ``--feed-msgs-per-s`` messages per second over all
  bearings, so the single intake keeps up) and every bearing's first index vector and
  health status arrived: the window buffers are full and one window was computed.

Figures: PSS (``/proc/<pid>/smaps_rollup``: shared pages split among the processes that
map them, the fair share of a process), USS (its private pages) and RSS (VmRSS; peak
VmHWM). Memory per added bearing is ``(mem(N_max) - mem(N_min)) / (N_max - N_min)``,
shown against the memory of a one-bearing process pair (what every bearing costs when
each has its own processes). Also: the samples each bearing received and missed, the
windows OK, and the exit codes of the stop by SIGINT. Nothing is asserted; a benchmark.

Run: ``python bench/bench_bearings_per_process.py --out /tmp/bpp.json [--counts 1 4 8]``
(needs the built workspace sourced: ``. install/setup.bash``).
"""
import argparse
import os
from pathlib import Path
import re
import signal
import sys
import tempfile
import time

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
for _pkg in ('bearing_msgs_py', 'bearing_sim', 'bearing_features', 'bearing_health'):
    sys.path.insert(0, str(ROOT / 'src' / _pkg))

from common import machine, memory_mb, write_json  # noqa: E402
from pipeline import FEAT_END, start_shared, wait_count, Watcher  # noqa: E402

BATCH = 500                 # samples per bearing per publishing step
KINDS = ('features', 'health')


def _feed(watcher, namespaces, rate_hz, seconds, msgs_per_s):
    """Publish ``seconds`` of per-sample messages to every namespace, interleaved and paced."""
    import numpy as np
    from bearing_msgs_py import qos, topics
    from bearing_msgs_py.sample_cdr import serialize_accel_batch
    from geometry_msgs.msg import Vector3Stamped
    pubs = {ns: watcher.node.create_publisher(Vector3Stamped, f'{ns}/{topics.ACCEL}',
                                              qos.SAMPLES_QOS) for ns in namespaces}
    end = time.monotonic() + 60
    while time.monotonic() < end and not all(p.get_subscription_count() for p in pubs.values()):
        time.sleep(0.1)
    n = int(rate_hz * seconds)
    rng = np.random.default_rng(0)
    stamps = (10 ** 11 + np.arange(n) * (1e9 / rate_hz)).astype(np.int64)
    t0, sent = time.monotonic(), 0
    for i in range(0, n, BATCH):
        for ns, pub in pubs.items():
            xyz = rng.normal(size=(min(BATCH, n - i), 3))
            for raw in serialize_accel_batch(stamps[i:i + BATCH], xyz, 'bearing_housing'):
                pub.publish(raw)
            sent += len(xyz)
            time.sleep(max(0.0, t0 + sent / msgs_per_s - time.monotonic()))
    return pubs, n, time.monotonic() - t0


def run_count(n, rate_hz, window_s, msgs_per_s, log):
    """Serve ``n`` bearings from one feature and one health process; return the figures."""
    from bearing_msgs_py.rosenv import DomainLease, isolated_env, remove_orphan_shm
    namespaces = [f'/bench/b{i}' for i in range(n)]
    res = {'n_bearings': n}
    tmp = tempfile.TemporaryDirectory(prefix='bench_bpp_')
    lease = DomainLease()
    procs, watcher = {}, None
    try:
        env = isolated_env(lease.domain_id)
        watcher = Watcher(lease.domain_id, namespaces)
        params = {'features': {'window_s': window_s},
                  'health': {'state_dir': str(Path(tmp.name) / 'state'), 'stale_after_s': 3600.0}}
        for kind, pkg in (('health', 'bearing_health'), ('features', 'bearing_features')):
            procs[kind] = start_shared(env, namespaces, pkg, kind, params[kind], tmp.name)
        t0 = time.monotonic()
        for kind, text in (('features', 'waiting for'), ('health', 'baseline ')):
            wait_count(procs[kind], text, n, kind)
        res['startup_s'] = time.monotonic() - t0
        time.sleep(2.0)
        res['idle'] = {k: memory_mb(p.pid) for k, p in procs.items()}
        _pubs, per_bearing, feed_s = _feed(watcher, namespaces, rate_hz, window_s + 1.0,
                                           msgs_per_s)
        res['feed'] = {'samples_per_bearing': per_bearing, 'wall_s': feed_s}
        end = time.monotonic() + 120 + 2 * n * window_s
        while time.monotonic() < end:
            idx, health = watcher.snapshot()
            if all(idx[ns] and health[ns] for ns in namespaces):
                break
            time.sleep(0.2)
        time.sleep(1.0)
        res['fed'] = {k: memory_mb(p.pid) for k, p in procs.items()}
        idx, health = watcher.snapshot()
        res['windows'] = sum(len(v) for v in idx.values())
        res['windows_ok'] = sum(1 for v in idx.values() for w in v if w[2] == 0)
        res['bearings_with_health'] = sum(1 for v in health.values() if v)
        res['exit_codes'] = {}
        for kind, p in procs.items():
            p.proc.send_signal(signal.SIGINT)
            try:
                res['exit_codes'][kind] = p.proc.wait(timeout=60)
            except Exception:  # noqa: BLE001 - reported as not stopped
                res['exit_codes'][kind] = None
        out = procs['features'].output()
        ends = FEAT_END.findall(out)
        res['received'] = sum(int(e[0]) for e in ends)
        res['missing'] = sum(int(e[1]) for e in ends)
        res['closing_lines'] = {'features': len(ends),
                                'health': len(re.findall(r'index vectors assessed', procs[
                                    'health'].output()))}
        log(f'  {n} bearing(s): PSS features {res["fed"]["features"]["pss_mb"]:.0f} MB, health '
            f'{res["fed"]["health"]["pss_mb"]:.0f} MB (idle '
            f'{res["idle"]["features"]["pss_mb"]:.0f} / {res["idle"]["health"]["pss_mb"]:.0f}); '
            f'windows OK {res["windows_ok"]}/{res["windows"]}, received {res["received"]}, '
            f'missing {res["missing"]}, exit {res["exit_codes"]}')
    finally:
        for p in procs.values():
            p.stop()
        if watcher is not None:
            watcher.close()
        lease.release()
        tmp.cleanup()
        remove_orphan_shm()
    return res


def per_added(runs, phase, key):
    """Return the memory per added bearing of ``phase``/``key``, MB, between the end counts."""
    a, b = runs[0], runs[-1]
    dn = b['n_bearings'] - a['n_bearings']
    if dn <= 0:
        return None
    return {kind: (b[phase][kind][key] - a[phase][kind][key]) / dn for kind in KINDS}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    ap.add_argument('--out', type=Path, default=None)
    ap.add_argument('--counts', type=int, nargs='+', default=[1, 4, 8])
    ap.add_argument('--rate', type=float, default=6000.0, help='sample rate, Hz')
    ap.add_argument('--window-s', type=float, default=10.0)
    ap.add_argument('--feed-msgs-per-s', type=float, default=20000.0,
                    help='sample messages per second over all bearings')
    a = ap.parse_args(argv)
    counts = sorted(set(a.counts))
    m = machine()
    runs = []
    for n in counts:
        try:
            runs.append(run_count(n, a.rate, a.window_s, a.feed_msgs_per_s,
                                  lambda s: print(s, flush=True)))
        except Exception as exc:  # noqa: BLE001 - a failed count is reported, the rest run
            runs.append({'n_bearings': n, 'error': f'{type(exc).__name__}: {exc}'})
            print(f'  {n} bearing(s): FAILED {exc}', flush=True)
    good = [r for r in runs if 'error' not in r]
    res = {'benchmark': 'bearings per process', 'machine': m,
           'args': {'counts': counts, 'rate_hz': a.rate, 'window_s': a.window_s,
                    'feed_msgs_per_s': a.feed_msgs_per_s},
           'load_avg_end': list(os.getloadavg()), 'runs': runs}
    if len(good) >= 2:
        for key in ('pss_mb', 'uss_mb', 'rss_mb'):
            res[f'per_added_{key}'] = per_added(good, 'fed', key)
            res[f'per_added_idle_{key}'] = per_added(good, 'idle', key)
        one = good[0]
        res['first_pair_pss_mb'] = {k: one['fed'][k]['pss_mb'] for k in KINDS}
        print(f'per added bearing (fed), MB: PSS {res["per_added_pss_mb"]}, USS '
              f'{res["per_added_uss_mb"]}; a {one["n_bearings"]}-bearing pair: PSS '
              f'{res["first_pair_pss_mb"]}', flush=True)
    if a.out:
        write_json(a.out, res)
    return 0 if good and len(good) == len(runs) else 1


if __name__ == '__main__':
    sys.exit(main())
