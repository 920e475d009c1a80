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
Simulator node: the bearing model streamed on the pipeline topics.

``ros2 run bearing_sim simulator``: the bearing model streamed as per-sample
geometry_msgs/Vector3Stamped on ``bearing/accel`` (``sample_transport`` ``sample``, the
default), as blocks of ``block_size`` samples on ``bearing/accel_block``
(:mod:`bearing_msgs_py.sample_block`; ``block``) or both, and the shaft speed on
``bearing/speed``. ``--bearings NS [NS ...]`` before ``--ros-args`` simulates one bearing
per namespace in this process, each with its own parameters (a params file matches them
by fully qualified name, ``/pump7/de/simulator:``).

Thin layer over :class:`bearing_sim.simulator.Simulator`. The samples are published by a
pacing thread of the node's own, never by an executor callback, so a busy executor (or
the parameter services) never holds the stream back. Each burst publishes the samples
that are due: the number is derived from the elapsed node-clock time (not from counting
bursts), so the stream does not drift; the stamps are the sample times
``t0 + k / sample_rate_hz`` on the node clock (with blocks: block ``i`` starts at
``t0 + i n / sample_rate_hz``, its samples follow at the block's period, as the block
contract defines them, and the per-sample topic of ``both`` carries the same stamps).
"""
from __future__ import annotations

from dataclasses import dataclass
import math
import sys
import threading
import time

from bearing_msgs_py import qos, sample_block, topics
from bearing_msgs_py.bearings import bearing_names
from bearing_msgs_py.node_shell import run_node
from bearing_msgs_py.params import declare_table, Param
from bearing_msgs_py.sample_cdr import serialize_accel_batch
from geometry_msgs.msg import Vector3Stamped
import numpy as np
from rclpy.node import Node
from std_msgs.msg import Float64, Float64MultiArray

from .faults import FAULTS, SEVERITIES
from .model import warm_up
from .simulator import Simulator
from .spec import Scenario

TIMER_PERIOD_S = 0.01          # burst period of the per-sample transport: 100 bursts per second
# At most this much signal per burst; a node behind catches up by many small bursts. Big
# ones cost more per message (24 kHz: 36 us/sample with 0.25 s bursts once behind, which
# kept it behind, against 12 us with 0.02 s; bench/pipeline.py).
MAX_BATCH_S = 0.02
MAX_SLEEP_S = 0.25             # longest sleep of the pacing thread between two bursts
TRANSPORTS = ('sample', 'block', 'both')
NS_PER_S = 1_000_000_000
SPEED_PERIOD_NS = NS_PER_S // 10   # bearing/speed at 10 Hz of the node clock
STATS_PERIOD_NS = 5 * NS_PER_S     # the stats line every 5 s
TICK_SLACK_S = SPEED_PERIOD_NS / NS_PER_S   # a tick waits for a burst at most this long


def _scenario_field_value(name, value):
    """Scenario value of a parameter: 0 means 'catalog/severity value' for two of them."""
    if name in ('damping', 'defect_size_mm'):
        return None if float(value) == 0.0 else float(value)
    if name == 'seed':
        return int(value)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return value
    return float(value)


# The scenario fields among the parameters (the rest shape the stream, not the model).
SCENARIO_PARAMS = ('bearing', 'speed_rpm', 'radial_load_n', 'clearance_um', 'damping', 'fault',
                   'fault_severity', 'defect_size_mm', 'fault_onset_s', 'imbalance_gm',
                   'misalignment', 'misalignment_type', 'seed', 'sample_rate_hz', 'background')

PARAMS = (
    Param('bearing', 'SKF 6204', 'catalog name: ' + ', '.join(bearing_names())),
    Param('speed_rpm', 1500.0, 'shaft speed, rpm', (0, 30000)),
    Param('radial_load_n', 0.0, 'radial load added to the rotor weight, N', (0, 1e5)),
    Param('clearance_um', 20.0, 'radial clearance e of eq. (2.3), um', (0, 200)),
    Param('damping', 0.0, 'damping c, N s/m (0 = catalog value, 572.4 oil for the 6204)',
          (0, 1e5)),
    Param('fault', 'none', 'localized defect: ' + ', '.join(FAULTS)),
    Param('fault_severity', 'small',
          ' or '.join(SEVERITIES) + ' (small: pulse 1.5 x healthy RMS)'),
    Param('defect_size_mm', 0.0, 'defect size, mm (0 = use fault_severity)', (0, 20)),
    Param('fault_onset_s', 0.0, 'simulated time of the first defect pulse, s', (0, 1e7)),
    Param('imbalance_gm', 0.0, 'unbalance, g m (Table 4.1: 1.52-5.11)', (0, 100)),
    Param('misalignment', 0.0, 'parallel offset (mm) or angle (deg, misalignment_type angular)',
          (0, 10)),
    Param('misalignment_type', 'parallel', 'parallel or angular'),
    Param('noise', True, 'add sensor noise at noise_snr_db'),
    Param('noise_snr_db', 30.0,
          'signal-to-noise ratio of the sensor noise, dB (w.r.t. healthy RMS)', (-20, 120)),
    Param('seed', 0, 'random seed (pulse slip, noise)', (0, 2 ** 31 - 1)),
    Param('sample_rate_hz', 6000.0, 'output sample rate, Hz', (100, 200000)),
    Param('realtime_factor', 1.0, 'simulated seconds per clock second (0 = as fast as possible)',
          (0, 100)),
    Param('frame_id', topics.DEFAULT_FRAME_ID, 'frame id of the samples'),
    Param('background', 'machine',
          'machine background of config/backgrounds.yaml (machine), or none: the bearing '
          'alone, as in the thesis'),
    Param('sample_transport', 'sample',
          'sample: one Vector3Stamped per sample on bearing/accel; block: blocks of '
          'block_size samples on bearing/accel_block; both; read at start', read_only=True),
    Param('block_size', 600, 'samples per bearing/accel_block message; read at start',
          (1, 1000000), read_only=True),
)


@dataclass(frozen=True)
class StreamSettings:
    """What the parameters make: the simulated scenario and how it is streamed."""

    scenario: Scenario
    frame_id: str
    realtime_factor: float
    sample_transport: str = 'sample'
    block_size: int = 600

    def __post_init__(self):
        if self.sample_transport not in TRANSPORTS:
            raise ValueError(f'sample_transport {self.sample_transport!r} is not one of '
                             + ', '.join(TRANSPORTS))
        if self.block_size < 1:
            raise ValueError(f'block_size {self.block_size} must be at least 1')
        if self.sample_transport != 'sample' and any(c.isspace() for c in self.frame_id):
            raise ValueError(f'frame_id {self.frame_id!r}: a block label cannot carry a '
                             'frame id with spaces')

    @property
    def per_sample(self) -> bool:
        """Say whether ``bearing/accel`` is published."""
        return self.sample_transport in ('sample', 'both')

    @property
    def blocks(self) -> bool:
        """Say whether ``bearing/accel_block`` is published."""
        return self.sample_transport in ('block', 'both')


def build_settings(vals) -> StreamSettings:
    """Build settings from parameter values; the Scenario raises ValueError with the reasons."""
    kw = {n: _scenario_field_value(n, vals[n]) for n in SCENARIO_PARAMS}
    kw['noise_snr_db'] = float(vals['noise_snr_db']) if vals['noise'] else None
    return StreamSettings(Scenario(duration_s=0.0, **kw), str(vals['frame_id']),
                          float(vals['realtime_factor']), str(vals['sample_transport']),
                          int(vals['block_size']))


def block_stamps_ns(stamp0_ns, k, fs, block_size):
    """
    Stamps of samples ``k`` (counted from ``stamp0_ns``) in blocks of ``block_size``.

    Block ``i`` starts at ``stamp0 + rint(i n T)`` ns with ``T = 1 / fs`` (counted from
    the origin, so the blocks do not drift); sample ``j`` of a block at its start
    ``+ rint(j T)``, in the arithmetic of
    :func:`bearing_msgs_py.sample_block.sample_stamps_ns`, so a decoded block gives its
    samples exactly these stamps.
    """
    period_s = 1.0 / fs
    i, j = np.divmod(np.asarray(k, dtype=np.int64), block_size)
    first = np.rint((i * block_size).astype(np.float64) * period_s * 1e9).astype(np.int64)
    return stamp0_ns + first + np.rint(j.astype(np.float64) * period_s * 1e9).astype(np.int64)


class SimulatorNode(Node):
    """Publishes the simulated accelerometer and the tachometer in real time."""

    def __init__(self, namespace=None):
        super().__init__('simulator', namespace=namespace)
        self.settings = declare_table(self, PARAMS, build_settings, self._apply_settings)
        self.scenario = self.settings.scenario
        self.frame_id = self.settings.frame_id
        self.rtf = self.settings.realtime_factor
        self.exit_code = 0
        warm_up()                                   # JIT (numba cache) before publishing
        self.sim = Simulator(self.scenario)
        self.sim.step(1)                            # exercise the whole chain once
        self.sim = Simulator(self.scenario)
        self.pub = self.block_pub = None
        if self.settings.per_sample:
            self.pub = self.create_publisher(Vector3Stamped, topics.ACCEL, qos.SAMPLES_QOS)
        if self.settings.blocks:
            self.block_pub = self.create_publisher(Float64MultiArray, topics.ACCEL_BLOCK,
                                                   qos.SAMPLES_QOS)
        self.speed_pub = self.create_publisher(Float64, topics.SPEED, qos.SPEED_QOS)
        # the stream's state, shared by the pacing thread and the parameter callback
        self._lock = threading.Lock()
        now = self.get_clock().now().nanoseconds
        self._stamp0_ns = now           # stamp of sample k = stamp0 + k / fs (since rate change)
        self._k = 0                     # samples simulated since the last rate change
        self._sent = 0                  # of them published (per sample, else in blocks)
        self._pending = []              # block transport: simulated, not yet in a block
        self._pace_ns = now             # pacing origin (clock) and sample count at it
        self._pace_k = 0
        self._cpu_sim = 0.0             # CPU seconds spent simulating / publishing
        self._cpu_pub = 0.0
        # the periodic speed and stats, ticking as timers made now would (see _ticks)
        self._speed_next_ns = now + SPEED_PERIOD_NS
        self._stats_next_ns = now + STATS_PERIOD_NS
        self._stop = threading.Event()
        self._failed = threading.Event()
        self._pacer = threading.Thread(target=self._pace, name=f'pace{self.get_namespace()}',
                                       daemon=True)
        self._pacer.start()
        on = ' and '.join(([topics.ACCEL] if self.settings.per_sample else [])
                          + ([topics.ACCEL_BLOCK] if self.settings.blocks else []))
        self.get_logger().info(
            f'simulating {self.scenario.bearing} at {self.scenario.speed_rpm} rpm, '
            f'{self.scenario.sample_rate_hz} Hz on {on}')

    # ---------------------------------------------------------------- params
    def _apply_settings(self, new: StreamSettings, _names):
        with self._lock:
            changes = {f: getattr(new.scenario, f) for f in new.scenario.__dataclass_fields__
                       if getattr(new.scenario, f) != getattr(self.scenario, f)
                       and f != 'duration_s'}
            if changes:
                self._apply(changes)             # a ValueError refuses the change
            self.scenario = new.scenario
            self.frame_id = new.frame_id
            if new.realtime_factor != self.rtf:
                self._pace_ns = self.get_clock().now().nanoseconds
                self._pace_k = self._k
                self.rtf = new.realtime_factor
            self.settings = new

    def _apply(self, changes):
        if 'sample_rate_hz' in changes:
            self._flush_blocks(partial=True)    # a block has one period
            # the next sample keeps the old spacing's continuation; count restarts
            self._stamp0_ns = int(self._stamps(np.array([self._k]))[0])
            self._k = self._sent = 0
            self._pace_ns = self.get_clock().now().nanoseconds
            self._pace_k = 0
        self.sim.update(**changes)

    # --------------------------------------------------------------- publish
    def _burst_period_s(self):
        """
        Sleep between bursts: 10 ms, or about a block when only blocks are published.

        At most ``MAX_SLEEP_S``, so that a parameter change (a paused stream resumed, a
        new rate) takes effect soon.
        """
        if self.settings.per_sample or self.rtf <= 0.0:
            return TIMER_PERIOD_S
        block_s = self.settings.block_size / (self.scenario.sample_rate_hz * self.rtf)
        return min(MAX_SLEEP_S, max(TIMER_PERIOD_S, block_s))

    def _pace(self):
        """
        Pacing thread: publish what is due, the speed, the stats; sleep until the next of them.

        The speed and the stats are done here, not by executor timers: each wake-up of the
        process's one executor rebuilds its wait set over the entities of every bearing of
        the process, so a 10 Hz timer per bearing cost each bearing more the more bearings
        shared the process (8 bearings: 0.026 core per bearing in the executor alone).
        A tick is served at the next burst if that comes within a tick period (each
        wake-up of the thread costs about 0.2 ms of CPU here), else the thread wakes for it.
        """
        try:
            next_burst = time.monotonic()
            while not self._stop.is_set() and self.context.ok():
                t0 = time.monotonic()
                if t0 >= next_burst:
                    behind = self._publish_due() >= self._cap()
                    # behind the clock: the next burst at once (each is capped)
                    next_burst = t0 if behind else t0 + self._burst_period_s()
                tick_in = self._ticks()
                wait = min(next_burst - time.monotonic(), tick_in + TICK_SLACK_S)
                if wait > 0.0:
                    self._stop.wait(wait)
        except Exception:  # noqa: BLE001 - reported, and the process ends with an error
            if self.context.ok() and not self._stop.is_set():
                self.get_logger().error('publishing stopped: ' + _exc_text())
                self.exit_code = 1
                self._failed.set()

    def _cap(self):
        fs = self.scenario.sample_rate_hz
        cap = max(1, int(MAX_BATCH_S * fs))
        if not self.settings.per_sample:
            # Blocks only: a burst wakes a block after the last, when a block and the
            # sample or two of the sleep's overshoot are due. A cap of one block left
            # those for a second, tiny burst at once: twice the bursts, as many steps.
            cap = max(cap, 2 * self.settings.block_size)
        return cap

    def _due(self) -> int:
        fs = self.scenario.sample_rate_hz
        cap = self._cap()
        if self.rtf <= 0.0:
            return cap
        el = (self.get_clock().now().nanoseconds - self._pace_ns) * 1e-9
        target = self._pace_k + int(math.floor(el * self.rtf * fs)) + 1
        return max(0, min(target - self._k, cap))

    def _stamps(self, k):
        fs = self.scenario.sample_rate_hz
        if self.settings.blocks:
            return block_stamps_ns(self._stamp0_ns, k, fs, self.settings.block_size)
        return self._stamp0_ns + (np.asarray(k, np.float64) * (1e9 / fs)).round().astype('int64')

    def _publish_due(self) -> int:
        """Simulate and publish the samples due now; return how many were simulated."""
        with self._lock:
            n = self._due()
            if n <= 0:
                return 0
            c0 = time.process_time()
            _, acc = self.sim.step(n)
            c1 = time.process_time()
            k0 = self._k
            self._k += n
            try:
                if self.settings.per_sample:
                    self._publish_samples(self._stamps(k0 + np.arange(n, dtype=np.int64)), acc)
                if self.settings.blocks:
                    self._pending.append(acc)
                    self._flush_blocks()
            except Exception:  # noqa: BLE001 - a Ctrl-C mid-batch invalidates the context
                if self.context.ok():
                    raise
            self._cpu_sim += c1 - c0
            self._cpu_pub += time.process_time() - c1
            return n

    def _publish_samples(self, stamps, acc):
        publish = self.pub.publish
        for raw in serialize_accel_batch(stamps, acc, self.frame_id):
            publish(raw)
            if not self.settings.blocks:
                self._sent += 1

    def _flush_blocks(self, partial=False):
        """Publish every complete block pending (and the incomplete rest if ``partial``)."""
        if not self._pending:
            return
        acc = np.concatenate(self._pending) if len(self._pending) > 1 else self._pending[0]
        bs = self.settings.block_size
        first_k = self._k - len(acc)             # every block starts at a multiple of bs
        fs = self.scenario.sample_rate_hz
        done = 0
        while len(acc) - done >= bs or (partial and done < len(acc)):
            m = min(bs, len(acc) - done)
            stamp = int(block_stamps_ns(self._stamp0_ns, first_k + done, fs, bs))
            self.block_pub.publish(sample_block.encode(sample_block.SampleBlock(
                stamp_ns=stamp, period_s=1.0 / fs, frame_id=self.frame_id,
                samples=acc[done:done + m])))
            done += m
            self._sent += m
        self._pending = [acc[done:]] if done < len(acc) else []

    def _log_stats(self):
        """
        Log the node's own accounting of samples and lag.

        Own accounting: samples published versus elapsed clock time since the last
        rate change, and the lag of the newest stamp behind the clock.
        """
        with self._lock:
            now = self.get_clock().now().nanoseconds
            el = (now - self._stamp0_ns) * 1e-9
            fs = self.scenario.sample_rate_hz
            sent = self._sent
            cpu_sim, cpu_pub = self._cpu_sim, self._cpu_pub
        lag = el - sent / fs
        self.get_logger().info(
            f'stats: published {sent} samples in {el:.3f} s of clock, '
            f'expected {el * fs:.0f} at {fs:g} Hz, lag {lag * 1e3:.1f} ms; '
            f'cpu simulate {cpu_sim:.2f} s, publish {cpu_pub:.2f} s')

    def _stop_pacing(self):
        self._stop.set()
        if self._pacer.is_alive() and self._pacer is not threading.current_thread():
            self._pacer.join(timeout=5.0)

    def finished(self):
        """Say whether the pacing thread failed: the shell then ends (exit code 1)."""
        return self._failed.is_set()

    def close(self):
        """Stop publishing, send the incomplete block, log the final count (loss accounting)."""
        self._stop_pacing()
        if self.settings.blocks and self.context.ok():
            with self._lock:
                try:
                    self._flush_blocks(partial=True)
                except Exception:  # noqa: BLE001 - the context went invalid meanwhile
                    if self.context.ok():
                        raise
        self._log_stats()

    def destroy_node(self):
        """Stop the pacing thread first: it must not publish on a destroyed node."""
        self._stop_pacing()
        return super().destroy_node()

    def _ticks(self) -> float:
        """
        Publish the speed and log the stats if their ticks have come; return s to the next.

        The ticks of timers on the node clock: every ``SPEED_PERIOD_NS`` (and
        ``STATS_PERIOD_NS``) from the node's start.
        """
        now = self.get_clock().now().nanoseconds
        if now >= self._speed_next_ns:
            self._publish_speed()
            self._speed_next_ns = _next_tick(self._speed_next_ns, now, SPEED_PERIOD_NS)
        if now >= self._stats_next_ns:
            self._log_stats()
            self._stats_next_ns = _next_tick(self._stats_next_ns, now, STATS_PERIOD_NS)
        return (min(self._speed_next_ns, self._stats_next_ns) - now) * 1e-9

    def _publish_speed(self):
        with self._lock:
            rpm = float(self.sim.scenario.speed_at([self.sim.time])[0])
        self.speed_pub.publish(Float64(data=rpm))


def _next_tick(due_ns, now_ns, period_ns):
    """Return the tick after ``due_ns``, served at ``now_ns``: ticks missed are skipped."""
    due_ns += period_ns
    if due_ns <= now_ns:
        due_ns += ((now_ns - due_ns) // period_ns + 1) * period_ns
    return due_ns


def _exc_text():
    import traceback
    return ' '.join(traceback.format_exc().split())[-500:]


def main(args=None):
    # the executor only serves parameters; the EventsExecutor does not rebuild a wait set
    # over every bearing's entities at each wake-up
    return run_node(SimulatorNode, args, bearings=True, executor='events')


if __name__ == '__main__':
    sys.exit(main())
