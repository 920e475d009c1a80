# Copyright 2026 Bearing monitoring team
#
# Licensed under the Apache License, Version 2.0 (the "License");
# you may not use this file except in compliance with the License.
# You may obtain a copy of the License at
#
#     http://www.apache.org/licenses/LICENSE-2.0
#
# Unless required by applicable law or agreed to in writing, software
# distributed under the License is distributed on an "AS IS" BASIS,
# WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
# See the License for the specific language governing permissions and
# limitations under the License.

"""
Tests of the simulator node in its own process.

The simulator node in its own process: sample rate without drift, speed topic,
parameters refused with a reason while the node keeps running.
"""
import struct
import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from bearing_msgs_py import qos, topics  # noqa: E402, I100
from bearing_msgs_py.rosenv import answer, DomainLease, isolated_env, NodeProcess  # noqa: E402
from geometry_msgs.msg import Vector3Stamped  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from std_msgs.msg import Float64  # noqa: E402

FS = 6000.0


class _Probe:
    """
    Test-side subscriber.

    The accel stream is taken by polling the subscription's handle (``take_message``, what the
    executor does inside) instead of one executor callback per message: a Python executor costs
    ~0.1-0.2 ms per message and, on this 2-core machine, a probe spinning at 6 kHz starved the node
    it was measuring.
    """

    def __init__(self, domain_id):
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=domain_id)
        self.node = rclpy.create_node('sim_probe', context=self.ctx)
        self.exe = rclpy.executors.SingleThreadedExecutor(context=self.ctx)
        self.exe.add_node(self.node)
        self.stamps = []
        self.recv = []
        self.speeds = []
        # raw (serialised) messages on a node no executor spins: only _drain takes them
        self.raw_node = rclpy.create_node('sim_probe_raw', context=self.ctx)
        self.acc_sub = self.raw_node.create_subscription(
            Vector3Stamped, topics.ACCEL, lambda _m: None, qos.SAMPLES_QOS, raw=True)
        self.node.create_subscription(Float64, topics.SPEED, self._on_speed, qos.SPEED_QOS)

    def _drain(self):
        sub = self.acc_sub
        got = 0
        with sub.handle:
            while True:
                r = sub.handle.take_message(sub.msg_type, True)
                if r is None:
                    return got
                sec, nsec = struct.unpack_from('<iI', r[0], 4)   # after the CDR encapsulation
                self.stamps.append(sec * 1_000_000_000 + nsec)
                self.recv.append(time.monotonic_ns())
                got += 1

    def _on_speed(self, msg):
        self.speeds.append((time.monotonic(), msg.data))

    def spin_for(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self._drain()
            self.exe.spin_once(timeout_sec=0.002)

    def set_params(self, params):
        from rclpy.parameter_client import AsyncParameterClient
        client = AsyncParameterClient(self.node, 'simulator')
        assert client.wait_for_services(timeout_sec=10.0)

        def spin():
            self._drain()
            self.exe.spin_once(timeout_sec=0.002)
        return answer(lambda: client.set_parameters(params), spin, timeout=30.0).results

    def close(self):
        self.exe.shutdown()
        self.raw_node.destroy_node()
        self.node.destroy_node()
        rclpy.shutdown(context=self.ctx)


def _run_node_check(duration, fs=FS):
    with DomainLease() as lease:
        env = isolated_env(lease.domain_id)
        args = ['--ros-args', '-p', f'sample_rate_hz:={fs}']
        with NodeProcess('bearing_sim', 'simulator', args=args, env=env,
                         module='bearing_sim.simulator_node') as proc:
            probe = _Probe(lease.domain_id)
            try:
                assert proc.wait_for_output('simulating', timeout=60), proc.output()
                probe.spin_for(1.5)                      # discovery + first bursts
                probe.stamps.clear()
                probe.recv.clear()
                probe.spin_for(duration)
                stamps = np.array(probe.stamps, dtype=np.int64)
                recv = np.array(probe.recv, dtype=np.int64)
                yield probe, proc, stamps, recv
            finally:
                probe.close()


def _check_rate(stamps, recv, duration, fs=FS):
    assert len(stamps) > 0.5 * fs * duration
    d = np.diff(stamps)
    # per-sample messages, exactly 1/fs apart, none lost or duplicated
    assert np.all(np.abs(d - 1e9 / fs) <= 1.0), np.unique(d)[:10]
    span = (stamps[-1] - stamps[0]) * 1e-9
    assert len(stamps) == pytest.approx(span * fs + 1, rel=1e-3)
    # The clock checks start 1 s after the first message: until then a reliable
    # subscriber still drains what was queued while discovery matched it, so its receive
    # times say when the subscriber caught up, not when the node published.
    steady = recv - recv[0] >= 1e9
    st, rv = stamps[steady], recv[steady]
    # the stamps advance with the receiving clock: slope within 0.1 %
    slope = np.polyfit((rv - rv[0]) * 1e-9, (st - st[0]) * 1e-9, 1)[0]
    assert slope == pytest.approx(1.0, abs=1e-3)
    # messages received over the window = rate x time within 0.1 % (+ one 20 ms burst)
    wall = (rv[-1] - rv[0]) * 1e-9
    assert abs(len(st) - fs * wall) <= 1e-3 * fs * wall + fs * 0.02
    assert abs(time.time_ns() - stamps[-1]) < 1e9


def _last_stats(text):
    import re
    m = re.findall(r'published (\d+) samples in ([\d.]+) s of clock, expected \d+ at '
                   r'([\d.]+) Hz, lag ([-\d.]+) ms', text)
    assert m, text[-2000:]
    n, el, fs, lag = m[-1]
    return int(n), float(el), float(fs), float(lag)


def test_node_rate_speed_and_parameter_refusal():
    for probe, proc, stamps, recv in _run_node_check(6.0):
        _check_rate(stamps, recv, 6.0)
        # node's own accounting: the newest sample is within ~two 20 ms bursts of the clock
        n, el, fs, lag = _last_stats(proc.output())
        assert fs == FS and 0.0 <= lag < 60.0
        assert probe.speeds and abs(probe.speeds[-1][1] - 1500.0) < 1e-9
        # a bad value is refused with a reason; the node keeps publishing
        res = probe.set_params([Parameter('fault', value='crack')])
        assert not res[0].successful and 'fault' in res[0].reason
        res = probe.set_params([Parameter('speed_rpm', value=-5.0)])
        assert not res[0].successful
        res = probe.set_params([Parameter('background', value='factory_floor')])
        assert not res[0].successful and 'background' in res[0].reason
        # a good value takes effect at run time
        res = probe.set_params([Parameter('speed_rpm', value=900.0),
                                Parameter('fault', value='inner'),
                                Parameter('background', value='none')])
        assert all(r.successful for r in res)
        n0 = len(probe.stamps)
        probe.spin_for(1.5)
        assert proc.alive()
        assert len(probe.stamps) - n0 > 0.5 * FS
        assert abs(probe.speeds[-1][1] - 900.0) < 1e-9
        d = np.diff(np.array(probe.stamps[n0 - 1:], dtype=np.int64))
        assert np.all(np.abs(d - 1e9 / FS) <= 1.0)


@pytest.mark.slow
def test_node_no_drift_over_60_s_at_6_khz():
    # no drift: over 60 s the count equals rate x time within 0.1 %
    for _probe, proc, stamps, recv in _run_node_check(60.0, fs=6000.0):
        n, el, fs, lag = _last_stats(proc.output())
        wall = (recv[-1] - recv[0]) * 1e-9
        slope = np.polyfit((recv - recv[0]) * 1e-9, (stamps - stamps[0]) * 1e-9, 1)[0]
        print(f'received {len(stamps)} samples in {wall:.3f} s (rate x time {6000 * wall:.0f}, '
              f'stamp/arrival slope {slope:.5f}); node: {n} samples in {el:.3f} s of clock, '
              f'lag {lag:.1f} ms')
        assert n == pytest.approx(el * fs, rel=1e-3) and lag < 100.0
        _check_rate(stamps, recv, 60.0, fs=6000.0)


def test_ctrl_c_while_publishing_flat_out_exits_cleanly():
    # realtime_factor 0 publishes batches back to back: the SIGINT lands mid-batch.
    import signal
    with DomainLease() as lease:
        for _ in range(3):
            node = NodeProcess('bearing_sim', 'simulator', env=isolated_env(lease.domain_id),
                               args=['--ros-args', '-p', 'realtime_factor:=0.0',
                                     '-p', 'sample_rate_hz:=24000.0'])
            try:
                assert node.wait_for_output('simulating', timeout=60), node.output()
                time.sleep(1.5)
                node.proc.send_signal(signal.SIGINT)
                code = node.proc.wait(timeout=20)
            finally:
                node.stop()
            out = node.output()
            assert code == 0 and 'Traceback' not in out, out


def test_a_batch_cut_short_by_shutdown_is_not_an_error():
    # What Ctrl-C does mid-batch: the context goes invalid between two publishes.
    from bearing_sim.simulator_node import SimulatorNode
    with DomainLease() as lease:
        ctx_env = isolated_env(lease.domain_id)
        import os
        os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = ctx_env['ROS_AUTOMATIC_DISCOVERY_RANGE']
        rclpy.init(domain_id=lease.domain_id)
        node = SimulatorNode()
        try:
            time.sleep(0.2)
            rclpy.shutdown()
            node._publish_due()           # raised "publisher's context is invalid" before
        finally:
            node.destroy_node()
            rclpy.try_shutdown()


class _StreamProbe:
    """Both sample topics of some namespaces, taken by polling (no executor per message)."""

    def __init__(self, domain_id, namespaces):
        from std_msgs.msg import Float64MultiArray
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=domain_id)
        self.node = rclpy.create_node('stream_probe', context=self.ctx)
        self.subs = {}
        for ns in namespaces:
            self.subs[ns] = {
                'accel': self.node.create_subscription(
                    Vector3Stamped, f'{ns}/{topics.ACCEL}', lambda _m: None,
                    qos.SAMPLES_QOS, raw=True),
                'block': self.node.create_subscription(
                    Float64MultiArray, f'{ns}/{topics.ACCEL_BLOCK}', lambda _m: None,
                    qos.SAMPLES_QOS),
                'speed': self.node.create_subscription(
                    Float64, f'{ns}/{topics.SPEED}', lambda _m: None, qos.SPEED_QOS)}
        self.got = {ns: {'accel': [], 'block': [], 'speed': []} for ns in namespaces}

    def spin_for(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            for ns, subs in self.subs.items():
                for kind, sub in subs.items():
                    with sub.handle:
                        while True:
                            r = sub.handle.take_message(sub.msg_type, sub.raw)
                            if r is None:
                                break
                            self.got[ns][kind].append(r[0])
            time.sleep(0.002)

    def publishers(self, topic):
        return self.node.count_publishers(topic)

    def set_params(self, target, params):
        # on a node of its own: an executor on self.node would take the samples
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.parameter_client import AsyncParameterClient
        node = rclpy.create_node('stream_probe_params', context=self.ctx)
        exe = SingleThreadedExecutor(context=self.ctx)
        exe.add_node(node)
        try:
            client = AsyncParameterClient(node, target)
            assert client.wait_for_services(timeout_sec=10.0)

            def spin():
                exe.spin_once(timeout_sec=0.01)
                self.spin_for(0.0)
            return answer(lambda: client.set_parameters(params), spin, timeout=30.0).results
        finally:
            exe.shutdown()
            node.destroy_node()

    def close(self):
        self.node.destroy_node()
        rclpy.shutdown(context=self.ctx)


def _decoded_blocks(msgs):
    from bearing_msgs_py import sample_block
    return [sample_block.decode(m) for m in msgs]


def _assert_blocks_tile(blocks, fs, size):
    """Block ``m`` after the first received starts ``m n / fs`` later (within 1 ns, no drift)."""
    assert blocks
    from bearing_msgs_py import sample_block
    period = 1.0 / fs
    assert all(b.period_s == period and b.n == size for b in blocks)
    first = np.array([b.stamp_ns for b in blocks], dtype=np.int64)
    # none lost, none repeated, and the ns roundings do not add up (blocks stamped from
    # the stream's origin, not each from the one before)
    m = np.arange(len(blocks), dtype=np.float64)
    assert np.all(np.abs((first - first[0]) - m * size * period * 1e9) <= 1.0), first
    stamps = np.concatenate([sample_block.sample_stamps_ns(b) for b in blocks])
    # consecutive blocks tile: one period between every two samples (ns rounding)
    assert np.all(np.abs(np.diff(stamps) - period * 1e9) <= 1.0), np.unique(np.diff(stamps))
    return stamps


def test_block_and_per_sample_transports_carry_the_same_samples_exactly():
    from bearing_msgs_py.sample_cdr import decode_vector3_stamped
    size = 250
    with DomainLease() as lease:
        args = ['--ros-args', '-p', 'sample_transport:=both', '-p', f'block_size:={size}',
                '-p', f'sample_rate_hz:={FS}']
        with NodeProcess('bearing_sim', 'simulator', args=args,
                         env=isolated_env(lease.domain_id)) as proc:
            probe = _StreamProbe(lease.domain_id, [''])
            try:
                assert proc.wait_for_output('simulating', timeout=60), proc.output()
                probe.spin_for(4.0)
            finally:
                probe.close()
    got = probe.got['']
    blocks = _decoded_blocks(got['block'])
    stamps = _assert_blocks_tile(blocks, FS, size)
    values = np.concatenate([b.samples for b in blocks])
    s_stamps, s_xyz, frames = decode_vector3_stamped(got['accel'])
    assert frames == {topics.DEFAULT_FRAME_ID}
    # the per-sample stream of the same node: the same stamps and the same values, bit for bit
    # (over the span both subscriptions received: they matched at different moments)
    inside = (stamps >= s_stamps[0]) & (stamps <= s_stamps[-1])
    at = np.searchsorted(s_stamps, stamps)
    assert inside.sum() > 2 * size
    assert np.array_equal(s_stamps[at[inside]], stamps[inside])
    assert np.array_equal(s_xyz[at[inside]], values[inside])
    assert all(b.frame_id == topics.DEFAULT_FRAME_ID for b in blocks)


def test_block_transport_alone_publishes_no_per_sample_topic():
    with DomainLease() as lease:
        args = ['--ros-args', '-p', 'sample_transport:=block', '-p', 'block_size:=600']
        with NodeProcess('bearing_sim', 'simulator', args=args,
                         env=isolated_env(lease.domain_id)) as proc:
            probe = _StreamProbe(lease.domain_id, [''])
            try:
                assert proc.wait_for_output('simulating', timeout=60), proc.output()
                probe.spin_for(2.5)
                accel_pubs = probe.publishers('/' + topics.ACCEL)
                block_pubs = probe.publishers('/' + topics.ACCEL_BLOCK)
            finally:
                probe.close()
    assert (accel_pubs, block_pubs) == (0, 1)
    assert not probe.got['']['accel']
    _assert_blocks_tile(_decoded_blocks(probe.got['']['block']), FS, 600)


@pytest.mark.parametrize('arg,word', [('sample_transport:=udp', 'sample_transport'),
                                      ('block_size:=0', 'block_size')])
def test_a_bad_transport_setting_is_refused_at_start(arg, word):
    with DomainLease() as lease:
        proc = NodeProcess('bearing_sim', 'simulator', args=['--ros-args', '-p', arg],
                           env=isolated_env(lease.domain_id))
        try:
            code = proc.proc.wait(timeout=60)
        finally:
            proc.stop()
    out = proc.output()
    assert code == 2 and 'error' in out and word in out and 'Traceback' not in out, out


def test_several_bearings_in_one_process_each_with_its_own_parameters(tmp_path):
    import signal
    params = tmp_path / 'sims.yaml'
    params.write_text(
        '/**:\n  ros__parameters:\n    sample_rate_hz: 2000.0\n'
        '/m1/de/simulator:\n  ros__parameters:\n    speed_rpm: 900.0\n'
        '    sample_transport: block\n    block_size: 100\n'
        '/m1/nde/simulator:\n  ros__parameters:\n    speed_rpm: 1200.0\n'
        '    frame_id: nde_housing\n')
    namespaces = ['/m1/de', '/m1/nde']
    with DomainLease() as lease:
        proc = NodeProcess('bearing_sim', 'simulator', env=isolated_env(lease.domain_id),
                           args=['--bearings', 'm1/de', 'm1/nde', '--ros-args',
                                 '--params-file', str(params)])
        try:
            probe = _StreamProbe(lease.domain_id, namespaces)
            try:
                deadline = time.monotonic() + 60
                while proc.output().count('simulating') < 2 and time.monotonic() < deadline:
                    time.sleep(0.2)
                probe.spin_for(3.0)
                pubs = {ns: (probe.publishers(f'{ns}/{topics.ACCEL}'),
                             probe.publishers(f'{ns}/{topics.ACCEL_BLOCK}'))
                        for ns in namespaces}
            finally:
                probe.close()
            proc.proc.send_signal(signal.SIGINT)
            code = proc.proc.wait(timeout=30)
        finally:
            proc.stop()
    out = proc.output()
    assert code == 0 and 'Traceback' not in out, out
    assert pubs == {'/m1/de': (0, 1), '/m1/nde': (1, 0)}, pubs
    de, nde = probe.got['/m1/de'], probe.got['/m1/nde']
    speeds = {ns: {m.data for m in probe.got[ns]['speed']} for ns in namespaces}
    assert speeds == {'/m1/de': {900.0}, '/m1/nde': {1200.0}}
    _assert_blocks_tile(_decoded_blocks(de['block']), 2000.0, 100)
    assert not de['accel'] and not nde['block']
    from bearing_msgs_py.sample_cdr import decode_vector3_stamped
    st, _, frames = decode_vector3_stamped(nde['accel'])
    assert frames == {'nde_housing'}
    assert np.all(np.abs(np.diff(st) - 1e9 / 2000.0) <= 1.0)
    # both bearings' final accounting at the stop: each its own rate, no traceback
    finals = [ln for ln in out.splitlines() if 'stats: published' in ln]
    assert any('m1.de.simulator' in ln for ln in finals)
    assert any('m1.nde.simulator' in ln for ln in finals)


def _udp_binds(pid):
    """Local addresses of the UDP sockets of process ``pid`` (from /proc)."""
    import os
    import socket
    inodes = set()
    for fd in os.listdir(f'/proc/{pid}/fd'):
        try:
            target = os.readlink(f'/proc/{pid}/fd/{fd}')
        except OSError:
            continue
        if target.startswith('socket:['):
            inodes.add(target[8:-1])
    binds = set()
    for line in open('/proc/net/udp').read().splitlines()[1:]:
        f = line.split()
        if f[9] in inodes:
            addr = socket.inet_ntoa(bytes.fromhex(f[1].split(':')[0])[::-1])
            binds.add(addr)
    return binds


def test_the_node_binds_its_udp_sockets_to_loopback_only():
    # the contract's Fast DDS profile: with the stock LOCALHOST range Fast DDS binds 0.0.0.0
    with DomainLease() as lease:
        env = isolated_env(lease.domain_id)
        with NodeProcess('bearing_sim', 'simulator', env=env) as proc:
            assert proc.wait_for_output('simulating', timeout=60), proc.output()
            binds = _udp_binds(proc.pid)
    assert binds == {'127.0.0.1'}, binds


def test_a_rate_change_ends_the_block_and_the_next_follows_without_gap():
    from bearing_msgs_py import sample_block
    with DomainLease() as lease:
        args = ['--ros-args', '-p', 'sample_transport:=block', '-p', 'block_size:=300',
                '-p', 'sample_rate_hz:=3000.0']
        with NodeProcess('bearing_sim', 'simulator', args=args,
                         env=isolated_env(lease.domain_id)) as proc:
            probe = _StreamProbe(lease.domain_id, [''])
            try:
                assert proc.wait_for_output('simulating', timeout=60), proc.output()
                probe.spin_for(1.5)
                res = probe.set_params('simulator', [Parameter('sample_rate_hz', value=5000.0)])
                assert all(r.successful for r in res)
                probe.spin_for(1.5)
            finally:
                probe.close()
    blocks = _decoded_blocks(probe.got['']['block'])
    periods = [b.period_s for b in blocks]
    cut = periods.index(1.0 / 5000.0)
    old, new = blocks[:cut], blocks[cut:]
    assert all(p == 1.0 / 3000.0 for p in periods[:cut]) and len(new) >= 2
    # the old rate's blocks are whole except the last, cut short at the change
    assert all(b.n == 300 for b in old[:-1]) and 1 <= old[-1].n <= 300
    assert all(b.n == 300 for b in new[:-1])
    last = sample_block.sample_stamps_ns(old[-1])[-1]
    # the first sample at the new rate is one old period after the last at the old one
    assert abs(new[0].stamp_ns - last - 1e9 / 3000.0) <= 1.0
    _assert_blocks_tile(new[:-1] if new[-1].n != 300 else new, 5000.0, 300)
