#!/usr/bin/env python3
"""
The simulator's publishing cost and lag over time, against one kind of reader.

    python bench/writer_cost.py [--reader none|count|features] [--rate 24000]
                                [--seconds 40] [--set K=V ...]
                                [--stall-at 20 --stall-for 1.0 | --kill-at 20]

One simulator (per-sample transport) at ``--rate`` and, on the same leased loopback
domain, no reader, a reader that only counts (a raw subscription taken in a loop: no
executor callback per message) or the feature node (10 s windows). Printed from the
simulator's own ``stats:`` lines every 5 s: samples published, lag of the newest stamp
behind the clock and the simulator's CPU per published sample (all its threads, Fast
DDS's included; cumulative), with the load average at start and end. ``--set K=V`` adds
an environment variable to every process (upper case, e.g.
``FASTRTPS_DEFAULT_PROFILES_FILE=/path/profile.xml``: the deployment's own profile) or a
feature node parameter (``features.compute_threads=1``).

``--stall-for D`` stops the reader (SIGSTOP, every thread, Fast DDS's receivers included)
for ``D`` seconds at ``--stall-at``: a reader stall of known length, as a window's analysis
burst makes one on a loaded machine. The simulator's CPU by thread (from
``/proc/<pid>/task``) is then printed for the span before the stall and for the span from
5 s after it to the end, so a writer that changes its sending path after the stall shows
which threads took the extra CPU. ``--kill-at S`` ends the reader with SIGKILL at ``S``
instead (a crashed node: the simulator's Fast DDS drops it only when its participant's
lease runs out); the span after it starts at once. Nothing is asserted.
"""
import argparse
import os
from pathlib import Path
import re
import signal
import subprocess
import sys
import time

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
for _pkg in ('bearing_msgs_py', 'bearing_sim'):
    sys.path.insert(0, str(HERE.parent / 'src' / _pkg))

from common import thread_cpu_seconds  # noqa: E402

STATS = re.compile(r'published (\d+) samples in ([\d.]+) s.*lag ([-\d.]+) ms; cpu simulate '
                   r'([\d.]+) s, publish ([\d.]+) s')
COUNT_READER = '''
import signal, sys, time
import rclpy
from bearing_msgs_py import qos, topics
from geometry_msgs.msg import Vector3Stamped
rclpy.init()
signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))  # rclpy's handler would not end the loop
node = rclpy.create_node('count_reader')
sub = node.create_subscription(Vector3Stamped, topics.ACCEL, lambda m: None,
                               qos.SAMPLES_QOS, raw=True)
got, end = 0, time.monotonic() + float(sys.argv[1])
print('waiting for samples', flush=True)
while time.monotonic() < end:
    with sub.handle:
        while sub.handle.take_message(sub.msg_type, True) is not None:
            got += 1
    time.sleep(0.005)
print(f'count_reader: {got} samples received', flush=True)
'''


def main(argv=None):
    from bearing_msgs_py.rosenv import DomainLease, isolated_env, NodeProcess
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[1])
    ap.add_argument('--reader', choices=('none', 'count', 'features'), default='features')
    ap.add_argument('--rate', type=float, default=24000.0)
    ap.add_argument('--seconds', type=float, default=40.0)
    ap.add_argument('--set', nargs='*', default=[], metavar='K=V')
    ap.add_argument('--stall-at', type=float, default=20.0,
                    help='seconds after the simulator started')
    ap.add_argument('--stall-for', type=float, default=0.0,
                    help='seconds the reader is stopped (0: no stall)')
    ap.add_argument('--kill-at', type=float, default=0.0,
                    help='seconds after the simulator started; the reader is killed (SIGKILL)')
    a = ap.parse_args(argv)
    if a.stall_for and (a.reader == 'none' or not 0 < a.stall_at < a.seconds - 10):
        ap.error('a stall needs a reader and --stall-at inside the run, 10 s before its end')
    if a.kill_at and (a.reader == 'none' or a.stall_for or not 0 < a.kill_at < a.seconds):
        ap.error('--kill-at needs a reader, no stall, and a time inside the run')
    pairs = dict(s.split('=', 1) for s in a.set)
    extra = {k: v for k, v in pairs.items() if k.isupper()}
    feat = [x for k, v in pairs.items() if k.startswith('features.')
            for x in ('-p', f'{k.split(".", 1)[1]}:={v}')]
    with DomainLease() as lease:
        env = isolated_env(lease.domain_id, extra=extra)
        reader = None
        if a.reader == 'features':
            reader = NodeProcess('bearing_features', 'features', env=env,
                                 args=['--ros-args', '-p', 'window_s:=10.0'] + feat)
            reader.wait_for_output('waiting for', timeout=120)
        elif a.reader == 'count':
            reader = subprocess.Popen([sys.executable, '-c', COUNT_READER,
                                       str(a.seconds + 60)], env=env, stdout=subprocess.PIPE,
                                      text=True)
            reader.stdout.readline()
        sim = NodeProcess('bearing_sim', 'simulator', env=env,
                          args=['--ros-args', '-p', f'sample_rate_hz:={a.rate}'])
        sim.wait_for_output('simulating', timeout=120)
        load0 = os.getloadavg()
        start = t0 = time.monotonic()
        threads0 = thread_cpu_seconds(sim.pid)
        spans = []
        if a.stall_for:
            time.sleep(a.stall_at)
            spans.append(('before the stall', t0, threads0, time.monotonic(),
                          thread_cpu_seconds(sim.pid)))
            os.kill(reader.pid, signal.SIGSTOP)
            time.sleep(a.stall_for)
            os.kill(reader.pid, signal.SIGCONT)
            time.sleep(5.0)
            t0, threads0 = time.monotonic(), thread_cpu_seconds(sim.pid)
        elif a.kill_at:
            time.sleep(a.kill_at)
            t0, threads1 = time.monotonic(), thread_cpu_seconds(sim.pid)
            spans.append(('before the kill', start, threads0, t0, threads1))
            threads0 = threads1
            os.kill(reader.pid, signal.SIGKILL)
        time.sleep(max(0.0, start + a.seconds - time.monotonic()))
        after = 'after the stall' if a.stall_for else 'after the kill' if a.kill_at else 'the run'
        spans.append((after, t0, threads0, time.monotonic(), thread_cpu_seconds(sim.pid)))
        load1 = os.getloadavg()
        sim.stop()
        tail = ''
        if isinstance(reader, NodeProcess):
            reader.stop()
            tail = [ln for ln in reader.output().splitlines() if 'samples received' in ln][-1:]
        elif reader is not None:
            reader.terminate()
            reader.wait()
    stall = (f', reader stopped {a.stall_for:g} s at {a.stall_at:g} s' if a.stall_for else
             f', reader killed at {a.kill_at:g} s' if a.kill_at else '')
    print(f'reader {a.reader}, {a.rate:g} Hz, set {pairs}{stall}; load {load0[0]:.2f} -> '
          f'{load1[0]:.2f}')
    for line in sim.output().splitlines():
        m = STATS.search(line)
        if m:
            n, el, lag, _sim, pub = m.groups()
            print(f'{float(el):7.1f} s  published {int(n):>8}  lag {float(lag):9.1f} ms  '
                  f'cpu {float(pub) / max(int(n), 1) * 1e6:5.1f} us/sample')
    for line in tail:
        print(line)
    for what, t0, c0, t1, c1 in spans:
        cores = {k: (c1[k] - c0.get(k, 0.0)) / (t1 - t0) for k in c1}
        busy = ', '.join(f'{k} {v:.3f}' for k, v in sorted(cores.items(), key=lambda kv: -kv[1])
                         if v >= 0.005)
        print(f'simulator threads, {what} ({t1 - t0:.0f} s), cores: total '
              f'{sum(cores.values()):.3f}: {busy}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
