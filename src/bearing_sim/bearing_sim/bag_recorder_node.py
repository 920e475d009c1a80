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
Record the pipeline's topics to a rosbag2 bag: ``ros2 run bearing_sim bag_recorder OUT``.

Subscribes with the contract's QoS to the serialized messages (no deserialization on
the hot path) and writes them with their receive time and the offered QoS, under the
fully qualified name as ``ros2 bag record`` does (``bearing/accel`` in namespace
``/pump7`` is recorded as ``/pump7/bearing/accel``). The samples are recorded in the form
they arrive: per sample (``bearing/accel``), as blocks (``bearing/accel_block``, recorded
by default too) or as ``bearing/imu`` when named in ``--topics``.
"""

import argparse
import queue
import sys
import threading
import time

from bearing_msgs_py import bagio, topics
from bearing_msgs_py.node_shell import run_node
from bearing_msgs_py.qos import qos_for
from rclpy.node import Node
from rclpy.utilities import remove_ros_args

# After a stop request the recorder keeps taking messages until a spin took none and none
# came for this long (a recorder starved of CPU for a moment still takes what is queued).
_QUIET_S = 0.3
DEFAULT_TOPICS = (topics.ACCEL, topics.ACCEL_BLOCK, topics.SPEED, topics.INDICES, topics.HEALTH,
                  topics.ALARMS, topics.DIAGNOSTICS)


def parse_args(argv):
    p = argparse.ArgumentParser(prog='bag_recorder', description=__doc__.splitlines()[0])
    p.add_argument('out', help='bag folder to create (must not exist)')
    p.add_argument('--topics', nargs='+', default=list(DEFAULT_TOPICS),
                   help='topics to record (relative names resolve in the node namespace)')
    p.add_argument('--duration', type=float, default=0.0, metavar='S',
                   help='stop after S seconds (0: until Ctrl-C)')
    p.add_argument('--storage', choices=('sqlite3', 'mcap'), default='sqlite3')
    p.add_argument('--compression', choices=('none', 'zstd'), default='zstd')
    return p.parse_args(argv)


class BagRecorder(Node):

    def __init__(self, args):
        super().__init__('bag_recorder')
        self._end = time.monotonic() + args.duration if args.duration > 0 else None
        self._queue = queue.SimpleQueue()
        self._last_rx = -float('inf')
        self._taken = 0                 # messages taken since the last draining() call
        self.counts = {}
        for topic in args.topics:
            msgtype = bagio.topic_type(topic)
            name = self.resolve_topic_name(topic)
            self.counts[name] = 0
            self.create_subscription(bagio.rclpy_type(msgtype), topic,
                                     lambda raw, n=name, t=msgtype: self._take(n, t, raw),
                                     qos_for(topic), raw=True)
        # sqlite objects belong to the thread that made them: the writer lives in its thread.
        self._writer = bagio.BagWriter(args.out, storage=args.storage,
                                       compression=None if args.compression == 'none' else 'zstd')
        self.error = None
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._write_loop, name='bag_writer', daemon=True)
        self._thread.start()

    def _write_loop(self):
        # Writing (and compressing) off the executor thread keeps intake at the sample rate.
        try:
            with self._writer as bag:
                while not (self._done.is_set() and self._queue.empty()):
                    try:
                        name, msgtype, t_ns, raw = self._queue.get(timeout=0.1)
                    except queue.Empty:
                        continue
                    bag.write_raw(name, t_ns, raw, msgtype=msgtype)
                    self.counts[name] += 1
        except Exception as exc:  # noqa: BLE001 - reported by close(), exit code 1
            self.error = exc

    def _take(self, name, msgtype, raw):
        self._last_rx = time.monotonic()
        self._taken += 1
        self._queue.put((name, msgtype, self.get_clock().now().nanoseconds, raw))

    def draining(self):
        """Return True while messages still arrive: on Ctrl-C the ones in flight are recorded."""
        taken, self._taken = self._taken, 0
        return taken > 0 or time.monotonic() - self._last_rx < _QUIET_S

    def finished(self):
        """Return True once ``--duration`` has passed (ends the spin loop)."""
        return self._end is not None and time.monotonic() >= self._end

    @property
    def exit_code(self):
        return 1 if self.error else 0

    def close(self):
        self._done.set()
        self._thread.join()
        self.get_logger().info(
            'recorded ' + ', '.join(f'{n}: {c}' for n, c in self.counts.items()))
        if self.error:
            self.get_logger().error(f'writing the bag failed: {self.error}')


def main(argv=None, executor='events'):
    argv = sys.argv if argv is None else argv
    args = parse_args(remove_ros_args(argv)[1:])
    # With the EventsExecutor a 6 kHz per-sample stream costs 50-90 us a sample, writing
    # included; the SingleThreadedExecutor fell behind and then took 2 ms a sample
    # (bench/recorder_cost.py).
    return run_node(lambda: BagRecorder(args), argv, executor=executor, prog='bag_recorder')


if __name__ == '__main__':
    sys.exit(main())
