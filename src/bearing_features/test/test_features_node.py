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

"""The feature node in its own process: samples in, one index vector per window out."""

import os
from pathlib import Path
import threading
import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from bearing_msgs_py import qos, topics  # noqa: E402, I100
from bearing_msgs_py.convert import msg_to_indices  # noqa: E402
from bearing_msgs_py.rosenv import answer, DomainLease, isolated_env, NodeProcess  # noqa: E402
from bearing_msgs_py.schema import CORE_INDEX_NAMES, INDEX_NAMES, WindowStatus  # noqa: E402
from geometry_msgs.msg import Vector3Stamped  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from std_msgs.msg import Float64, Float64MultiArray  # noqa: E402

# On the shared 2-core machine the default run streams 2 kHz so that the Python
# publisher of the test, not the node, is never the bottleneck (a lost sample would
# show as a GAP window); the slow variant streams the thesis rate, 6 kHz.
FS = 2000.0


def _serialize(stamps_ns, xyz, frame='bearing_housing'):
    from bearing_msgs_py.convert import arrays_to_accel_msgs
    from rclpy.serialization import serialize_message
    return [serialize_message(m) for m in arrays_to_accel_msgs(stamps_ns, xyz, frame)]


class _Probe:

    def __init__(self, domain_id):
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=domain_id)
        self.node = rclpy.create_node('features_probe', context=self.ctx)
        self.exe = rclpy.executors.SingleThreadedExecutor(context=self.ctx)
        self.exe.add_node(self.node)
        self.pub = self.node.create_publisher(Vector3Stamped, topics.ACCEL, qos.SAMPLES_QOS)
        self.speed_pub = self.node.create_publisher(Float64, topics.SPEED, qos.SPEED_QOS)
        self.vectors = []
        self.node.create_subscription(Float64MultiArray, topics.INDICES,
                                      lambda m: self.vectors.append(msg_to_indices(m)),
                                      qos.INDICES_QOS)

    def spin_for(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.exe.spin_once(timeout_sec=0.01)

    def wait_for_subscriber(self, timeout=30.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end and (self.pub.get_subscription_count() == 0):
            self.spin_for(0.1)
        return self.pub.get_subscription_count() > 0

    def stream(self, stamps_ns, xyz, rate_hz, speed_rpm=None):
        """Publish samples paced at ``rate_hz`` in 50 ms bursts."""
        raws = _serialize(stamps_ns, xyz)
        burst = int(rate_hz * 0.05)
        t0 = time.monotonic()
        for i in range(0, len(raws), burst):
            for r in raws[i:i + burst]:
                self.pub.publish(r)
            if speed_rpm is not None and (i // burst) % 2 == 0:
                self.speed_pub.publish(Float64(data=float(speed_rpm)))
            ahead = t0 + (i + burst) / rate_hz - time.monotonic()
            self.spin_for(max(ahead, 0.0))

    def set_params(self, params):
        from rclpy.parameter_client import AsyncParameterClient
        client = AsyncParameterClient(self.node, 'features')
        assert client.wait_for_services(timeout_sec=15.0)
        return answer(lambda: client.set_parameters(params),
                      lambda: self.exe.spin_once(timeout_sec=0.01), timeout=30.0).results

    def close(self):
        self.exe.shutdown()
        self.node.destroy_node()
        rclpy.shutdown(context=self.ctx)


def _thread_nice(pid):
    """Niceness of each thread of ``pid``, by thread id (``/proc/<pid>/task/*/stat`` field 19)."""
    out = {}
    for task in Path(f'/proc/{pid}/task').iterdir():
        try:
            stat = task.joinpath('stat').read_text()
        except OSError:
            continue
        out[int(task.name)] = int(stat.rsplit(')', 1)[1].split()[16])
    return out


def test_lowering_a_threads_priority_leaves_the_caller_and_passes_to_its_threads():
    from bearing_features.features_node import lower_thread_priority
    base = os.getpriority(os.PRIO_PROCESS, threading.get_native_id())
    seen = {}

    def lowered():
        seen['returned'] = lower_thread_priority(7)
        seen['own'] = os.getpriority(os.PRIO_PROCESS, threading.get_native_id())
        child = threading.Thread(target=lambda: seen.update(
            child=os.getpriority(os.PRIO_PROCESS, threading.get_native_id())))
        child.start()
        child.join()

    t = threading.Thread(target=lowered)
    t.start()
    t.join()
    want = min(19, base + 7)
    assert seen == {'returned': want, 'own': want, 'child': want}
    assert os.getpriority(os.PRIO_PROCESS, threading.get_native_id()) == base
    assert lower_thread_priority(0) is None


def _signal(n, fs=FS, seed=0):
    t = np.arange(n) / fs
    rng = np.random.default_rng(seed)
    xyz = 0.5 * rng.standard_normal((n, 3))
    xyz[:, 1] += 2.0 * np.sin(2 * np.pi * 25.0 * t)
    return xyz


@pytest.mark.parametrize('fs', [FS, pytest.param(6000.0, marks=pytest.mark.slow)])
def test_node_publishes_one_index_vector_per_window_and_refuses_bad_parameters(fs):
    with DomainLease() as lease:
        env = isolated_env(lease.domain_id)
        args = ['--ros-args', '-p', 'window_s:=1.0', '-p', 'axis:=y', '-p', 'speed_rpm:=1500.0']
        with NodeProcess('bearing_features', 'features', args=args, env=env,
                         module='bearing_features.features_node') as proc:
            probe = _Probe(lease.domain_id)
            try:
                assert proc.wait_for_output('waiting for', timeout=60), proc.output()
                assert probe.wait_for_subscriber(), proc.output()
                n = int(3.2 * fs)
                stamps = 5_000_000_000 + (np.arange(n) * (1e9 / fs)).round().astype(np.int64)
                probe.stream(stamps, _signal(n, fs), fs, speed_rpm=1200.0)
                end = time.monotonic() + 30
                while len(probe.vectors) < 3 and time.monotonic() < end:
                    probe.spin_for(0.2)
                vecs = probe.vectors
                assert len(vecs) == 3, proc.output()
                for v in vecs:
                    assert list(v) == list(INDEX_NAMES)
                    assert v['status'] == float(WindowStatus.OK), (v, proc.output())
                    assert v['window_s'] == 1.0
                    assert v['sample_rate_hz'] == pytest.approx(fs, rel=1e-3)
                    # from bearing/speed, not the parameter
                    assert v['speed_rpm'] == 1200.0
                    assert all(np.isfinite(v[k]) for k in CORE_INDEX_NAMES
                               if k not in ('lle', 'nie_ref')), v
                    # nie_ref waits for its reference: 10 windows (reference_windows).
                    assert np.isnan(v['nie_ref']), v
                    # the analysed axis is y: RMS of 2 sin + noise(0.5) = sqrt(2 + 0.25)
                    assert v['rms'] == pytest.approx(1.5, rel=0.05)
                np.testing.assert_allclose(
                    np.diff([v['window_end_s'] for v in vecs]), 1.0, atol=1e-3)
                # The analysis yields the CPU: its thread runs worker_nice (10) above the
                # intake (the main thread, which spins the executor) and Fast DDS's threads.
                nice = _thread_nice(proc.pid)
                assert set(nice.values()) == {nice[proc.pid], min(19, nice[proc.pid] + 10)}, nice

                bad = probe.set_params([Parameter('window_s', value=-1.0)])
                assert not bad[0].successful and 'window_s' in bad[0].reason
                bad = probe.set_params([Parameter('axis', value='w')])
                assert not bad[0].successful and 'axis' in bad[0].reason
                bad = probe.set_params([Parameter('bearing', value='no such bearing')])
                assert not bad[0].successful
                ok = probe.set_params([Parameter('axis', value='x')])
                assert ok[0].successful
                assert proc.alive()
            finally:
                probe.close()
            code = proc.stop(timeout=10.0)
            assert code == 0, proc.output()


def test_node_reports_bad_windows_without_indices():
    with DomainLease() as lease:
        env = isolated_env(lease.domain_id)
        args = ['--ros-args', '-p', 'window_s:=0.5']
        with NodeProcess('bearing_features', 'features', args=args, env=env,
                         module='bearing_features.features_node') as proc:
            probe = _Probe(lease.domain_id)
            try:
                assert proc.wait_for_output('waiting for', timeout=60), proc.output()
                assert probe.wait_for_subscriber(), proc.output()
                n = int(1.6 * FS)
                stamps = 1_000_000_000 + (np.arange(n) * (1e9 / FS)).round().astype(np.int64)
                xyz = _signal(n)
                xyz[int(0.7 * FS), 1] = np.nan                     # second window: NaN
                probe.stream(stamps, xyz, FS)
                end = time.monotonic() + 30
                while len(probe.vectors) < 3 and time.monotonic() < end:
                    probe.spin_for(0.2)
                status = [v['status'] for v in probe.vectors]
                assert status == [WindowStatus.OK, WindowStatus.NONFINITE,
                                  WindowStatus.OK], proc.output()
                bad = probe.vectors[1]
                assert all(np.isnan(bad[k]) for k in CORE_INDEX_NAMES)
                assert bad['status_duration_s'] > 0
            finally:
                probe.close()
            assert proc.stop(timeout=10.0) == 0, proc.output()


def test_node_gives_one_verdict_per_burst_with_the_exact_rate_from_epoch_stamps():
    # A burst recorder (PRONOSTIA-like: a short burst every 10 s) stamped in epoch time.
    fs, burst_n, n_bursts = 2000.0, 1200, 4                   # 0.6 s bursts, >= 1024 samples
    with DomainLease() as lease:
        env = isolated_env(lease.domain_id)
        args = ['--ros-args', '-p', 'window_s:=1.0', '-p', 'speed_rpm:=1500.0']
        with NodeProcess('bearing_features', 'features', args=args, env=env,
                         module='bearing_features.features_node') as proc:
            probe = _Probe(lease.domain_id)
            try:
                assert proc.wait_for_output('waiting for', timeout=60), proc.output()
                assert probe.wait_for_subscriber(), proc.output()
                t0 = 1_700_000_000_000_000_000
                one = (np.arange(burst_n) * (1e9 / fs)).round().astype(np.int64)
                stamps = np.concatenate([t0 + k * 10_000_000_000 + one for k in range(n_bursts)])
                probe.stream(stamps, _signal(stamps.size, fs), fs)
                end = time.monotonic() + 30
                while len(probe.vectors) < n_bursts - 1 and time.monotonic() < end:
                    probe.spin_for(0.2)
                probe.spin_for(1.0)
                vecs = probe.vectors
                # The last burst is judged when a next one begins: n - 1 verdicts, all OK.
                assert [v['status'] for v in vecs] == [float(WindowStatus.OK)] * (n_bursts - 1), \
                    proc.output()
                for k, v in enumerate(vecs):
                    assert v['sample_rate_hz'] == pytest.approx(fs, rel=1e-7)
                    assert v['window_s'] == pytest.approx(burst_n / fs, rel=1e-6)
                    assert v['window_end_s'] == pytest.approx(
                        t0 * 1e-9 + k * 10.0 + (burst_n - 1) / fs, abs=1e-5)
            finally:
                probe.close()
            assert proc.stop(timeout=10.0) == 0, proc.output()
