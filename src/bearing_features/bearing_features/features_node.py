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
``ros2 run bearing_features features``: index vectors from the accelerometer stream.

Subscribes the samples as ``sample_input`` says (:mod:`bearing_features.intake`):
``bearing/accel`` (per-sample geometry_msgs/Vector3Stamped), ``bearing/accel_block``
(std_msgs/Float64MultiArray sample blocks, :mod:`bearing_msgs_py.sample_block`) and/or
``bearing/imu`` (per-sample sensor_msgs/Imu), all with SAMPLES_QOS, and ``bearing/speed``
(std_msgs/Float64, rpm); publishes one ``bearing/indices`` Float64MultiArray per window
(schema of :mod:`bearing_msgs_py.schema`).

The intake callbacks only append the message to a list (per-sample messages serialized,
``raw=True``; a block is one message per many samples, deserialized by rclpy). A worker
thread takes the lists every ``POLL_S``, decodes them in one numpy call, feeds the window
assembler (:mod:`bearing_features.window`) and computes the indices
(:func:`bearing_features.indices.compute_indices`, numba kernels that release the GIL),
so a window being processed never stalls the intake. ``bearing/speed`` carries no stamp:
each speed is stamped with the samples it arrived with (:mod:`bearing_features.speed_track`),
so a window analysed late still gets the speed of its own samples.

``ros2 run bearing_features features --bearings m1/de m1/nde --ros-args --params-file
p.yaml`` serves several bearings from one process (one node per namespace, one executor,
the kernels compiled once; :func:`bearing_msgs_py.node_shell.run_node`), each with the
parameters of its fully qualified name (``/m1/de/features:``) and its own worker thread.
"""

from dataclasses import replace
import os
import sys
import threading
import time

from bearing_msgs_py import qos, topics
from bearing_msgs_py.convert import indices_to_msg
from bearing_msgs_py.node_shell import make_executor, run_node
from bearing_msgs_py.params import declare_table, Param
from bearing_msgs_py.schema import CORE_INDEX_NAMES, SCHEMA_VERSION, STATUS_TEXT, WindowStatus
from geometry_msgs.msg import Vector3Stamped
import numpy as np
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import qos_policy_name_from_kind, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Imu
from std_msgs.msg import Float64, Float64MultiArray

from .correlation_dimension import default_workers
from .indices import compute_indices, IndexConfig
from .intake import decode_batch, inputs_of, InputSelector, SOURCES
from .reference import ReferenceRms
from .speed_track import SpeedTrack
from .stream_config import StreamConfig
from .window import analysis_signal, WindowAssembler

POLL_S = 0.05
MAX_REASONS = 32       # distinct refusal reasons logged at once; beyond, throttled
INPUT_TOPICS = {'vector3': topics.ACCEL, 'block': topics.ACCEL_BLOCK, 'imu': topics.IMU}
# Changes of these rebuild the window assembler (the window at hand is dropped).
WINDOW_PARAMS = {'window_s', 'hop_s', 'axis', 'analysis_rate_hz', 'min_burst_samples'}

PARAMS = (
    Param('window_s', 10.0, 'window length, s (thesis: 10 s)', (0.1, 600.0)),
    Param('hop_s', 0.0, 'start-to-start spacing of windows, s; 0 = window_s', (0.0, 600.0)),
    Param('axis', 'y', 'accelerometer axis analysed: x (horizontal), y (vertical) or z (axial)',
          dynamic_typing=True),
    Param('bearing', 'SKF 6204',
          'catalog name of the monitored bearing (defect frequencies, eq. 5.4)'),
    Param('speed_rpm', 1500.0, 'shaft speed used when bearing/speed is silent, rpm',
          (1.0, 30000.0)),
    Param('speed_timeout_s', 2.0, 'bearing/speed older than this is ignored and speed_rpm used, s',
          (0.1, 3600.0)),
    Param('executor', 'events',
          "'events' (rclpy.experimental.EventsExecutor, fastest intake) or 'single' "
          '(SingleThreadedExecutor); read once at start', read_only=True),
    Param('compute_threads', 0,
          'threads sharing the correlation-dimension pair pass; 0 = every core, divided '
          'among the bearings of the process (--bearings); read once at start',
          (0, 256), read_only=True),
    Param('worker_nice', 10,
          'niceness added to the analysis thread (decoding, windows, indices) and the threads '
          'it starts: on a busy machine the analysis waits, not the intake and its DDS '
          'threads; 0 = the priority of the intake; read once at start', (0, 19),
          read_only=True),
    Param('analysis_rate_hz', 0.0,
          '0 = analyse at the stream rate; else integer multiples of this rate are decimated '
          'to it first (6000 = the thesis, at the cost of the band above 3 kHz)', (0.0, 1.0e6)),
    Param('frame_id', '',
          "frame id the samples must carry ('' = the first one received); samples from "
          'another frame make their window BAD_FRAME'),
    Param('reference_windows', 10,
          'nie_ref: windows per speed bin whose mean RMS becomes the reference (learned again '
          'after a restart); read once at start', (1, 100000), read_only=True),
    Param('nie_reference_rms', 0.0,
          'nie_ref: reference RMS, m/s^2, used at every speed; 0 = learn it; read once at start',
          (0.0, 1.0e4), read_only=True),
    Param('min_burst_samples', 1024,
          'a burst shorter than window_s (a step longer than 5 windows ends it) is analysed '
          'when it has this many samples; 0 = no burst handling', (0, 10000000)),
    Param('machine_group', 2,
          'ISO 20816-3 machine group: 1 (300 kW - 50 MW) or 2 (15 - 300 kW); read once at start',
          (1, 2), read_only=True),
    Param('foundation', 'rigid',
          "ISO 20816-3 foundation: 'rigid' or 'flexible'; read once at start", read_only=True),
    Param('sample_input', 'auto',
          "samples read: 'auto' (whichever of bearing/accel, bearing/accel_block, bearing/imu "
          "delivers first), 'vector3' (bearing/accel, one Vector3Stamped per sample), 'block' "
          "(bearing/accel_block sample blocks) or 'imu' (bearing/imu, the linear_acceleration "
          'of one sensor_msgs/Imu per sample); read once at start', read_only=True),
    Param('imu_reliability', 'reliable',
          "bearing/imu subscription: 'reliable' (the samples QoS) or 'best_effort' (for drivers "
          'that publish with the sensor-data QoS; lost samples then show as gaps); read once '
          'at start', read_only=True),
)


def imu_qos(reliability):
    """
    Return the QoS of the ``bearing/imu`` subscription.

    A reliable subscription does not match a best-effort publisher (the sensor-data QoS
    many drivers use; the node logs the incompatible policy); a best-effort one matches both.
    """
    if reliability == 'reliable':
        return qos.SAMPLES_QOS
    return QoSProfile(history=qos.SAMPLES_QOS.history, depth=qos.SAMPLES_QOS.depth,
                      reliability=ReliabilityPolicy.BEST_EFFORT,
                      durability=qos.SAMPLES_QOS.durability)


def build_config(vals):
    """Return the stream settings of parameter values (StreamConfig raises ValueError)."""
    return StreamConfig(**{k: v for k, v in vals.items() if k != 'executor'})


def lower_thread_priority(increment):
    """
    Add ``increment`` to the calling thread's niceness (at most 19); return the new niceness.

    On Linux niceness belongs to each thread and the threads it starts inherit it, so the
    analysis thread and its correlation-dimension pool yield the CPU to the intake and to
    Fast DDS's threads. Returns None when the platform has no per-thread niceness (or for
    an ``increment`` of 0, which changes nothing).
    """
    if increment <= 0 or not sys.platform.startswith('linux'):
        return None
    tid = threading.get_native_id()
    try:
        os.setpriority(os.PRIO_PROCESS, tid,
                       min(19, os.getpriority(os.PRIO_PROCESS, tid) + int(increment)))
        return os.getpriority(os.PRIO_PROCESS, tid)
    except OSError:
        return None


def missing_samples(stamps_ns, prev_ns=None, period_ns=None):
    """
    Count the samples missing inside a stream, judged from the stamps (intake accounting).

    Parameters
    ----------
    stamps_ns : ndarray of int64
        Stamps of a batch as received, ns.
    prev_ns : int, optional
        Last stamp of the previous batch (a gap between batches counts too).
    period_ns : float, optional
        Sample period; default the median positive step of this batch (or the
        previous value when the batch has fewer than two steps).

    Returns
    -------
    missing : int
        Sum over steps longer than 1.5 periods of ``round(step / period) - 1``.
        Backward steps (time jumps) are not counted.
    period_ns : float or None
        The period used, for the next batch.

    """
    st = np.asarray(stamps_ns, dtype=np.int64)
    if prev_ns is not None:
        st = np.concatenate(([np.int64(prev_ns)], st))
    steps = np.diff(st).astype(float)
    pos = steps[steps > 0]
    if pos.size >= 2 or (pos.size and period_ns is None):
        period_ns = float(np.median(pos))
    if period_ns is None or not pos.size:
        return 0, period_ns
    big = pos[pos > 1.5 * period_ns]
    return int(np.sum(np.round(big / period_ns) - 1)), period_ns


class FeaturesNode(Node):
    """Window assembly and index computation for one bearing."""

    def __init__(self, namespace=None):
        super().__init__('features', namespace=namespace)
        self._reconfigure = threading.Event()
        self.config = declare_table(self, PARAMS, build_config, self._apply_config)
        self._frame = None                         # the frame id learned from the first sample

        self._lock = threading.Lock()
        self._pending = {s: [] for s in SOURCES}
        self._selector = InputSelector(inputs_of(self.config.sample_input))
        self.n_refused = 0                         # sample blocks refused (layout, schema tag)
        self.n_ignored = 0                         # messages of an input not read (auto)
        self._reading = None                       # the input read, once it delivered
        self._reasons = set()                      # why blocks were refused, logged once each
        self._speeds = []                          # rpm received since the last batch
        self._speed_track = SpeedTrack()           # ... stamped on the stream's time axis
        self._wake = threading.Event()
        self._stop = threading.Event()
        self.n_received = 0
        # samples missing inside the stream (stamp gaps)
        self.n_missing = 0
        self._first_ns = None
        self._last_ns = None
        self._period_ns = None
        self.n_windows = 0
        self._index_config = IndexConfig(cd_workers=self.config.compute_threads or None,
                                         machine_group=self.config.machine_group,
                                         foundation=self.config.foundation)
        self._reference = ReferenceRms(self.config.reference_windows,
                                       fixed=self.config.nie_reference_rms)

        # Load the compiled kernels now: a first window would otherwise hold the intake
        # thread off for a quarter of a second while they load.
        compute_indices(np.random.default_rng(0).standard_normal(12000), 6000.0, 1500.0,
                        config=self._index_config)
        self.pub = self.create_publisher(Float64MultiArray, topics.INDICES, qos.INDICES_QOS)
        self._subscribe_samples()
        self.create_subscription(Float64, topics.SPEED, self._on_speed, qos.SPEED_QOS)
        self._assembler = WindowAssembler(self.config.window_config())
        self._worker = threading.Thread(target=self._work, name='features-worker', daemon=True)
        self._worker.start()
        self.get_logger().info(
            f'features: {self.config.bearing}, axis {self.config.axis}, '
            f'window {self.config.window_s} s, waiting for '
            f'{" or ".join(INPUT_TOPICS[s] for s in self._selector.inputs)}')

    # -- parameters ---------------------------------------------------------------------

    def _apply_config(self, config, names):
        self.config = config               # one reference swap: the worker reads it whole
        if names & WINDOW_PARAMS:
            self._reconfigure.set()

    # -- intake (executor thread): append only ----------------------------------------

    def _subscribe_samples(self):
        inputs = self._selector.inputs
        if 'vector3' in inputs:
            self.create_subscription(Vector3Stamped, topics.ACCEL, self._on_accel,
                                     qos.SAMPLES_QOS, raw=True)
        if 'block' in inputs:
            self.create_subscription(Float64MultiArray, topics.ACCEL_BLOCK, self._on_block,
                                     qos.SAMPLES_QOS)
        if 'imu' in inputs:
            self.create_subscription(
                Imu, topics.IMU, self._on_imu, imu_qos(self.config.imu_reliability), raw=True,
                event_callbacks=SubscriptionEventCallbacks(
                    incompatible_qos=self._on_imu_incompatible))

    def _on_imu_incompatible(self, event):
        policy = qos_policy_name_from_kind(event.last_policy_kind)
        hint = (" (a best-effort driver: set imu_reliability:='best_effort')"
                if policy == 'RELIABILITY' else '')
        self.get_logger().warning(
            f'{topics.IMU}: a publisher offers incompatible QoS, policy {policy}; no samples '
            f'will be received from it{hint}')

    def _on_accel(self, raw):
        with self._lock:
            self._pending['vector3'].append(raw)

    def _on_block(self, msg):
        with self._lock:
            self._pending['block'].append(msg)

    def _on_imu(self, raw):
        with self._lock:
            self._pending['imu'].append(raw)

    def _on_speed(self, msg):
        if np.isfinite(msg.data) and msg.data > 0:
            with self._lock:
                self._speeds.append(float(msg.data))

    # -- worker thread ---------------------------------------------------------------

    def _stamp_speeds(self, stamps_ns):
        """Stamp the speeds that came with a batch of samples, spread over its stamps."""
        with self._lock:
            speeds, self._speeds = self._speeds, []
        m = len(speeds)
        at = stamps_ns[(np.arange(1, m + 1) * (len(stamps_ns) - 1)) // max(m, 1)]
        for t, rpm in zip(at, speeds):
            self._speed_track.add(int(t), rpm)

    def _window_speed(self, w):
        """Return the mean speed that arrived with the window's samples, else ``speed_rpm``."""
        start = w.origin_ns + round(w.t_start * 1e9)
        end = w.origin_ns + round(w.t_end * 1e9)
        return self._speed_track.window_speed(start, end, self.config.speed_timeout_s,
                                              float(self.config.speed_rpm))

    def _work(self):
        nice = lower_thread_priority(self.config.worker_nice)
        if nice is None and self.config.worker_nice:
            self.get_logger().warning('worker_nice: the analysis thread runs at the priority '
                                      'of the intake (no per-thread niceness here)')
        while not self._stop.is_set():
            self._stop.wait(POLL_S)
            try:
                self._process_pending()
            except Exception as exc:  # noqa: BLE001 - a bad batch must not end the node
                self.get_logger().error(f'features worker: {type(exc).__name__}: {exc}')

    def _process_pending(self):
        if self._reconfigure.is_set():
            self._reconfigure.clear()
            self._assembler = WindowAssembler(self.config.window_config())
        batch = self._take_batch()
        if batch is None or not batch.n:
            return
        bad_frame = self._bad_frames(batch)
        self._account(batch.stamps_ns)
        self._stamp_speeds(batch.stamps_ns)
        axis = self.config.axis_column
        for w in self._assembler.push_ns(batch.stamps_ns, batch.xyz[:, axis],
                                         bad_frame=bad_frame):
            self._publish_window(w)

    def _take_batch(self):
        """Return the samples of the input read that arrived since the last call (or None)."""
        with self._lock:
            pending, self._pending = self._pending, {s: [] for s in SOURCES}
        delivered = [s for s, items in pending.items() if items]
        if not delivered:
            return None
        active, ignored, switched = self._selector.choose(delivered, time.monotonic())
        log = self.get_logger()
        if switched is not None:
            log.warning(f'{INPUT_TOPICS[switched]} silent for over '
                        f'{self._selector.switch_after_s:g} s: reading samples from '
                        f'{INPUT_TOPICS[active]} now')
        elif active is not None and not self._reading:
            log.info(f'reading samples from {INPUT_TOPICS[active]}')
        self._reading = self._reading or active
        if ignored:
            self.n_ignored += sum(len(pending[s]) for s in ignored)
            log.warning(f'samples also arrive on {", ".join(INPUT_TOPICS[s] for s in ignored)}; '
                        f'ignored: this node reads {INPUT_TOPICS[active]} (set sample_input '
                        'to choose)', throttle_duration_sec=30.0)
        if active is None or not pending[active]:
            return None
        batch = decode_batch(active, pending[active])
        if batch.refused:
            self._log_refused(batch, INPUT_TOPICS[active])
        self.n_received += batch.n
        return batch

    def _log_refused(self, batch, topic):
        """Log refused blocks: each new reason at once, repeats at most every 5 s."""
        self.n_refused += len(batch.refused)
        head = (f'{len(batch.refused)} of {batch.messages} sample blocks on {topic} refused, '
                'their samples are missing (a gap)')
        # The reason without the block's name: 'block 5 ... s): <reason>'.
        new = [r for r in batch.refused if r.partition('): ')[2] not in self._reasons]
        if new and len(self._reasons) < MAX_REASONS:
            self._reasons.update(r.partition('): ')[2] for r in new)
            self.get_logger().error(f'{head}: {"; ".join(new[:3])}')
        else:
            self.get_logger().error(f'{head}: {batch.refused[0]}', throttle_duration_sec=5.0)

    def _bad_frames(self, batch):
        """Return a per-sample mask of the samples with an unexpected frame id (None: all fine)."""
        want = str(self.config.frame_id) or self._frame
        if not want:
            want = self._frame = batch.first_frame()
        if batch.frames == {want}:
            return None
        mask = batch.bad_frame_mask(want)
        self.get_logger().warning(
            f'{int(mask.sum())} samples from frame(s) {sorted(batch.frames - {want})}, '
            f'expected {want!r}: their window is not analysed', throttle_duration_sec=5.0)
        return mask

    def _account(self, stamps_ns):
        missing, self._period_ns = missing_samples(stamps_ns, self._last_ns, self._period_ns)
        self.n_missing += missing
        if self._first_ns is None:
            self._first_ns = int(stamps_ns[0])
        self._last_ns = int(stamps_ns[-1])

    def _publish_window(self, w):
        speed = self._window_speed(w)
        values = {'schema_version': float(SCHEMA_VERSION), 'window_end_s': w.end_s,
                  'window_s': w.window_s, 'sample_rate_hz': w.fs, 'speed_rpm': speed,
                  'status': float(int(w.status)), 'status_duration_s': w.status_duration_s}
        if w.ok:
            config = self.config
            x, fs = analysis_signal(w.samples[:, 0], w.fs, float(config.analysis_rate_hz))
            try:
                values.update(compute_indices(x, fs, speed, bearing=str(config.bearing),
                                              config=self._index_config,
                                              nie_reference_rms=self._reference.reference(speed)))
                self._reference.update(speed, values['rms'])
            except ValueError as exc:
                self.get_logger().warning(
                    f'window ending {w.end_s:.3f}: indices not computed: {exc}')
                values['status'] = float(int(WindowStatus.TOO_SHORT))
        else:
            self.get_logger().warning(
                f'window ending {w.end_s:.3f} s: {STATUS_TEXT[w.status]} '
                f'for {w.status_duration_s:.3g} s ({w.reason}); no indices',
                throttle_duration_sec=5.0)
            values.update(dict.fromkeys(CORE_INDEX_NAMES, float('nan')))
        self.pub.publish(indices_to_msg(values))
        self.n_windows += 1

    def close(self, timeout=5.0):
        """Stop the worker thread (after it finishes the window at hand) and drain the intake."""
        self._stop.set()
        self._worker.join(timeout)
        try:
            batch = self._take_batch()
            if batch is not None and batch.n:
                self._account(batch.stamps_ns)
        except ValueError as exc:
            self.get_logger().error(f'features: last samples not decoded: {exc}')
        span = ('no stamps' if self._first_ns is None else
                f'stamps {self._first_ns * 1e-9:.6f} to {self._last_ns * 1e-9:.6f} s')
        refused = (f', {self.n_refused} sample blocks refused' if self.n_refused else '')
        ignored = (f', {self.n_ignored} messages of a second input ignored'
                   if self.n_ignored else '')
        self.get_logger().info(f'features: {self.n_received} samples received, '
                               f'{self.n_missing} missing inside the stream (stamp gaps), {span}, '
                               f'{self.n_windows} windows published{refused}{ignored}')


def share_cores(nodes):
    """
    Check that the bearings of one process agree on the executor; share the cores.

    A ``compute_threads`` of 0 means every core for a process of one bearing; with N
    bearings it becomes ``max(1, cores // N)`` threads each, so bearings whose windows
    end together (started together, same ``window_s``) do not run N times as many
    pair-pass threads as there are cores. An explicit ``compute_threads`` is kept.

    Raises
    ------
    ValueError
        When the nodes ask for different executors (one executor serves them all).

    """
    kinds = {n.get_parameter('executor').value for n in nodes}
    if len(kinds) > 1:
        raise ValueError(f"the bearings of one process share one executor: 'executor' must be "
                         f'the same for all, got {sorted(kinds)}')
    if len(nodes) < 2:
        return
    threads = max(1, default_workers() // len(nodes))
    for node in nodes:
        if not node.config.compute_threads:
            node._index_config = replace(node._index_config, cd_workers=threads)
            node.get_logger().info(f'compute_threads 0: {threads} correlation-dimension '
                                   f'thread(s), the cores shared by {len(nodes)} bearings')


def main(args=None):
    return run_node(FeaturesNode, args, bearings=True, prepare=share_cores,
                    executor=lambda node: make_executor(node.get_parameter('executor').value))


if __name__ == '__main__':
    sys.exit(main())
