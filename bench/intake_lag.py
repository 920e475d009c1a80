#!/usr/bin/env python3
"""
How far the feature node's intake falls behind while it analyses a window.

    python bench/intake_lag.py [--rate 24000] [--seconds 60] [--runs 1]
                               [--set K=V ...] [--out out/intake_lag.json]

One simulator (per-sample transport) at ``--rate`` and one feature node (10 s windows)
on a leased loopback domain. The feature node runs in a process of this script that wraps
two of its methods: every 240th sample message its intake callback takes, the lag of
that sample (wall clock minus the sample's stamp, decoded from the message's bytes), and
the start and end of each window's analysis. Printed per run: the lag's median, 99th
percentile and maximum, the worst lag from each analysis's start to 1 s after its end, and
the simulator's lag at the end (its ``stats:`` line). ``--set K=V`` adds an environment
variable to both processes (upper case, e.g. ``FASTRTPS_DEFAULT_PROFILES_FILE=...``) or a
feature node parameter (``features.worker_nice=0``). Nothing is asserted.
"""
import argparse
import json
import os
from pathlib import Path
import struct
import subprocess
import sys
import tempfile
import time

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
for _pkg in ('bearing_msgs_py', 'bearing_sim', 'bearing_features'):
    sys.path.insert(0, str(HERE.parent / 'src' / _pkg))

from pipeline import SIM_STATS  # noqa: E402

EVERY = 240


def run_node(out_path, ros_args):
    """Run the feature node with its intake and analyses timed; write them to ``out_path``."""
    from bearing_features import features_node as fn
    lags, analyses, count = [], [], [0]
    on_accel, publish_window = fn.FeaturesNode._on_accel, fn.FeaturesNode._publish_window

    def timed_on_accel(node, raw):
        count[0] += 1
        if count[0] % EVERY == 0:
            sec, nsec = struct.unpack_from('<iI', raw, 4)     # after the CDR header
            now = time.time_ns()
            lags.append((now * 1e-9, (now - (sec * 10**9 + nsec)) * 1e-6))
        on_accel(node, raw)

    def timed_publish_window(node, w):
        t0 = time.time()
        publish_window(node, w)
        analyses.append((t0, time.time()))

    fn.FeaturesNode._on_accel = timed_on_accel
    fn.FeaturesNode._publish_window = timed_publish_window
    try:
        return fn.main([sys.argv[0]] + ros_args)
    finally:
        Path(out_path).write_text(json.dumps({'lags': lags, 'analyses': analyses}))


def one_run(a, extra_env, feat_args, tmp):
    import numpy as np
    from bearing_msgs_py.rosenv import DomainLease, isolated_env, NodeProcess
    with DomainLease() as lease:
        env = isolated_env(lease.domain_id, extra=extra_env)
        feat = subprocess.Popen(
            [sys.executable, __file__, '--node', str(tmp), '--ros-args', '-p',
             'window_s:=10.0'] + feat_args, env=env, stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT, text=True)
        for line in feat.stdout:
            if 'waiting for' in line:
                break
        sim = NodeProcess('bearing_sim', 'simulator', env=env,
                          args=['--ros-args', '-p', f'sample_rate_hz:={a.rate}'])
        load0 = os.getloadavg()[0]
        time.sleep(a.seconds)
        sim.stop()
        feat.send_signal(2)
        feat.communicate(timeout=30)
        load1 = os.getloadavg()[0]
    d = json.loads(tmp.read_text())
    lags = np.array(d['lags']).reshape(-1, 2)
    sim_lags = [float(m[5]) for m in SIM_STATS.findall(sim.output())]
    t0 = lags[0, 0] if lags.size else 0.0
    # the last line is the simulator's final one, after the stop: the one before is the run's
    res = {'load': [load0, load1], 'sim_lag_ms_at_end': sim_lags[-2] if len(sim_lags) > 1
           else None, 'samples_timed': int(len(lags)), 'analyses': []}
    if lags.size:
        res.update(lag_ms_median=float(np.median(lags[:, 1])),
                   lag_ms_p99=float(np.percentile(lags[:, 1], 99)),
                   lag_ms_max=float(lags[:, 1].max()))
    for start, end in d['analyses']:
        sel = (lags[:, 0] >= start) & (lags[:, 0] <= end + 1.0)
        res['analyses'].append({'start_s': start - t0, 'duration_s': end - start,
                                'worst_lag_ms': float(lags[sel, 1].max()) if sel.any()
                                else None})
    return res


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ['--node']:
        return run_node(argv[1], argv[2:])
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    ap.add_argument('--rate', type=float, default=24000.0)
    ap.add_argument('--seconds', type=float, default=60.0)
    ap.add_argument('--runs', type=int, default=1)
    ap.add_argument('--set', nargs='*', default=[], metavar='K=V')
    ap.add_argument('--out', type=Path)
    a = ap.parse_args(argv)
    pairs = dict(s.split('=', 1) for s in a.set)
    extra = {k: v for k, v in pairs.items() if k.isupper()}
    feat = [x for k, v in pairs.items() if k.startswith('features.')
            for x in ('-p', f'{k.split(".", 1)[1]}:={v}')]
    runs = []
    with tempfile.TemporaryDirectory(prefix='intake_lag_') as tmp:
        for i in range(a.runs):
            r = one_run(a, extra, feat, Path(tmp) / f'run{i}.json')
            runs.append(r)
            worst = ', '.join(f'{x["start_s"]:.0f} s: {x["duration_s"]:.2f} s / '
                              f'{x["worst_lag_ms"]:.0f} ms' for x in r['analyses']
                              if x['worst_lag_ms'] is not None)
            print(f'run {i}: {a.rate:g} Hz, set {pairs}; intake lag median '
                  f'{r.get("lag_ms_median", float("nan")):.1f}, p99 '
                  f'{r.get("lag_ms_p99", float("nan")):.1f}, max '
                  f'{r.get("lag_ms_max", float("nan")):.1f} ms; simulator lag at the end '
                  f'{r["sim_lag_ms_at_end"]} ms; load {r["load"][0]:.2f} -> {r["load"][1]:.2f}'
                  f'\n  analyses (start: duration / worst intake lag to 1 s after): {worst}',
                  flush=True)
    if a.out:
        a.out.parent.mkdir(parents=True, exist_ok=True)
        a.out.write_text(json.dumps({'args': vars(a) | {'out': str(a.out)}, 'runs': runs},
                                    indent=1))
    return 0


if __name__ == '__main__':
    sys.exit(main())
