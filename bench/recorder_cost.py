#!/usr/bin/env python3
"""
The bag recorder's CPU on a per-sample stream, with its executor against the other one.

    python bench/recorder_cost.py [--rate 6000] [--seconds 10] [--repeats 3] [--out F.json]

A bag of ``--seconds`` of per-sample ``bearing/accel`` at ``--rate`` is played at real time
(``bag_player --wait-for-subscribers``) into ``bag_recorder`` on a leased loopback domain,
once with the recorder's own executor (the EventsExecutor) and once with rclpy's
SingleThreadedExecutor, alternating, ``--repeats`` times each. Reported per run: the
recorder's CPU seconds (all threads, from ``/proc``) from the start of playback until it
stopped, the samples it recorded out of those played, and whether the player saw every
sample acknowledged (it waits at most 60 s). The ratio is single over events, in the same
invocation. Nothing is asserted.
"""
import argparse
import os
from pathlib import Path
import signal
import subprocess
import sys
import tempfile
import time

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
for _pkg in ('bearing_msgs_py', 'bearing_sim'):
    sys.path.insert(0, str(HERE.parent / 'src' / _pkg))

from common import cpu_seconds, machine, ratio, stats, write_json  # noqa: E402

# ``bag_recorder`` with the executor named first on the command line.
RECORDER = ('import sys; from bearing_sim.bag_recorder_node import main; '
            'sys.exit(main(sys.argv[:1] + sys.argv[2:], executor=sys.argv[1]))')
# The recorder's start (imports, rclpy) is over by then and not counted.
_START_S = 5.0


def write_bag(path, rate, seconds):
    import numpy as np
    from bearing_msgs_py import bagio
    n = int(rate * seconds)
    stamps = 1_767_225_600_000_000_000 + np.round(np.arange(n) * 1e9 / rate).astype(np.int64)
    xyz = np.random.default_rng(1).normal(size=(n, 3))
    with bagio.BagWriter(path) as bag:
        bag.write_accel('bearing/accel', stamps, xyz, 'bearing_housing')
    return n


def one_run(executor, bag, out, played):
    from bearing_msgs_py import bagio, rosenv
    with rosenv.DomainLease() as lease:
        env = rosenv.isolated_env(lease.domain_id)
        rec = subprocess.Popen([sys.executable, '-c', RECORDER, executor, str(out),
                                '--topics', 'bearing/accel'], env=env,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            time.sleep(_START_S)
            cpu0 = cpu_seconds(rec.pid)
            t0 = time.monotonic()
            player = rosenv.NodeProcess('bearing_sim', 'bag_player', env=env,
                                        args=[str(bag), '--wait-for-subscribers', '30'])
            player.proc.wait(timeout=600)
            wall = time.monotonic() - t0
        finally:
            rec.send_signal(signal.SIGINT)
            # wait4 gives the recorder's CPU to its end, the drain after the stop included
            _, status, usage = os.wait4(rec.pid, 0)
            rec.returncode = os.waitstatus_to_exitcode(status)
        cpu = usage.ru_utime + usage.ru_stime - cpu0
        recorded = sum(1 for t, _, _, _ in bagio.read_raw(out) if t == '/bearing/accel')
        return {'executor': executor, 'cpu_s': cpu, 'wall_s': wall, 'played': played,
                'recorded': recorded, 'cpu_us_per_sample': 1e6 * cpu / max(recorded, 1),
                'all_acknowledged': 'not every sample acknowledged' not in player.output()}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    p.add_argument('--rate', type=float, default=6000.0)
    p.add_argument('--seconds', type=float, default=10.0)
    p.add_argument('--repeats', type=int, default=3)
    p.add_argument('--out', type=Path)
    args = p.parse_args(argv)
    info = {'machine': machine(), 'rate_hz': args.rate, 'seconds': args.seconds, 'runs': []}
    with tempfile.TemporaryDirectory() as tmp:
        bag = Path(tmp) / 'in'
        played = write_bag(bag, args.rate, args.seconds)
        for i in range(args.repeats):
            for executor in ('events', 'single'):
                r = one_run(executor, bag, Path(tmp) / f'out_{executor}_{i}', played)
                info['runs'].append(r)
                print(f'{executor:6s}: recorder {r["cpu_s"]:.1f} s CPU '
                      f'({r["cpu_us_per_sample"]:.0f} us per recorded sample), player done in '
                      f'{r["wall_s"]:.1f} s, recorded {r["recorded"]} of {played}, all '
                      f'acknowledged: {r["all_acknowledged"]}', flush=True)
    per = {k: stats([r['cpu_us_per_sample'] for r in info['runs'] if r['executor'] == k])
           for k in ('events', 'single')}
    info['cpu_us_per_sample'] = per
    info['single_over_events'] = ratio(per['single'], per['events'])
    info['load_avg_end'] = list(os.getloadavg())
    q = info['single_over_events']
    print(f'CPU per recorded sample, single / events: {q["median"]:.1f} '
          f'[{q["min"]:.1f}-{q["max"]:.1f}] (load {info["machine"]["load_avg"]} -> '
          f'{info["load_avg_end"]})')
    if args.out:
        write_json(args.out, info)


if __name__ == '__main__':
    main()
