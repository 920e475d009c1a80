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
Health node: ``bearing/indices`` in; ``bearing/health``, ``bearing/alarms``, ``/diagnostics`` out.

``ros2 run bearing_health health --ros-args -r __ns:=/pump7/drive_end`` (the bearing
identity, ``pump7/drive_end``, comes from the namespace unless ``bearing_id`` is given)

Thin layer over the mode's engine: :class:`bearing_health.baseline_monitor.BaselineMonitor`
(``threshold_mode`` ``baseline``, the default: the two-sided verdict on a learned
per-speed baseline and the remaining life) or :class:`bearing_health.engine.HealthEngine`
(``thesis``: the thesis's absolute limits plus ANFIS; ``relative``: the thesis rules on
baseline-relative limits). It decodes index vectors,
publishes one DiagnosticStatus per window on ``bearing/health`` (reliable,
transient-local), STALE when nothing arrived for ``stale_after_s``, the status on
``bearing/alarms`` only when the level changes, and, as diagnostic_updater does, the
latest status with its age on ``/diagnostics`` every ``diagnostic_updater.period``
named ``'<fully qualified node name>: bearing health'`` (unique per node, for the
standard aggregator and rqt_robot_monitor). In the default mode the services
``~/relearn`` and ``~/relearn_all`` (``std_srvs/Trigger``) forget the baseline of the
current speed, or of every speed and the remaining life's history, and learn again.

``ros2 run bearing_health health --bearings m1/de m1/nde --ros-args --params-file p.yaml``
serves several bearings from one process (one node per namespace on one executor,
:func:`bearing_msgs_py.node_shell.run_node`), each with the parameters of its fully
qualified name (``/m1/de/bearing_health:``), its own baseline and its own state file.
The executor is rclpy's EventsExecutor where it exists: a SingleThreadedExecutor rebuilds
its wait set from every entity of every node at each wake-up, which made 16 idle bearings
cost 0.16 of a core (0.014 with events).
"""

from dataclasses import replace
import os
from pathlib import Path
import sys

from bearing_health.baseline_monitor import BaselineMonitor, load_prior
from bearing_health.degradation import packaged_prior_path
from bearing_health.engine import HealthEngine
from bearing_health.health_model import config_path, DEFAULT_MODEL, HealthModel
from bearing_health.settings import BASELINE_MODE, settings_from
from bearing_health.state import state_path
from bearing_msgs_py import qos, topics
from bearing_msgs_py.convert import msg_to_indices, report_to_status
from bearing_msgs_py.node_shell import run_node
from bearing_msgs_py.params import declare_table, Param
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

# diagnostic_updater's task naming: '<fully qualified node name>: <task>'.
DIAGNOSTIC_TASK = 'bearing health'
DIAGNOSTIC_PERIOD_PARAM = 'diagnostic_updater.period'
AGE_KEY = 'age_s'

PARAMS = (
    Param('bearing_id', '',
          "bearing identity: the state file name and the reports' name ('' = the node's "
          "namespace, e.g. pump7/drive_end; 'bearing' at the root namespace)", read_only=True),
    Param('hardware_id', '',
          "DiagnosticStatus hardware_id, e.g. the sensor serial ('' = the bearing identity)"),
    Param('bearing', 'SKF 6204',
          'catalog bearing type; the diagnosis ANFIS grade is used only for the bearing it was '
          "trained on ('' = unknown: rules only)"),
    Param('stale_after_s', 30.0, 'publish STALE when no index vector arrived for this long, s',
          (0.1, 86400.0)),
    Param('debounce_windows', 3, 'windows a new level must persist before it is entered or left',
          (1, 1000)),
    Param('trend_windows', 1,
          'windows averaged into one step of the trend and the forecasts (1 = every window)',
          (1, 1000)),
    Param('threshold_mode', BASELINE_MODE,
          "'baseline' (two-sided verdict on a learned per-speed baseline, remaining life), "
          "'thesis' (thesis T_N=2.1, T_C=6, T_M=2.4 plus the ANFIS grade) or 'relative' "
          '(thesis rules at 3x normal NIE/MACW, 6/8.1 x normal CD, section 7.4)',
          read_only=True),
    Param('baseline_s', 1800.0,
          'seconds of input over which the normal values are learned, per speed '
          '(thesis: 30 min)', (0.0, 30.0 * 86400.0)),
    Param('baseline_min_windows', 10,
          "baseline: non-overlapping windows a speed's baseline needs at least", (4, 100000),
          read_only=True),
    Param('false_alarm_rate', 1e-3,
          'baseline: probability that one healthy window exceeds the Warning limit',
          (1e-9, 0.2), read_only=True),
    Param('speed_bin_rel', 0.05,
          'baseline: half-width of a speed bin relative to its speed (0.05 = +-5 %); '
          'another speed learns its own baseline', (0.001, 0.5), read_only=True),
    Param('raise_windows', 2,
          'baseline: consecutive windows a higher level needs before it is entered',
          (1, 1000)),
    Param('clear_windows', 6,
          'baseline: consecutive windows below the level before it is left', (1, 1000)),
    Param('rul_prior_path', '',
          "baseline: remaining-life prior JSON ('' = the installed prognosis_prior.json, "
          "'none' = no remaining life)", read_only=True),
    Param('state_dir', os.path.join(os.path.expanduser('~'), '.ros', 'bearing_health'),
          "folder of the persisted baseline/alarm state ('' = do not persist)", read_only=True),
    Param('model_path', '',
          f"trained model JSON ('' = the installed {DEFAULT_MODEL}, 'none' = rules only)",
          read_only=True),
    Param(DIAGNOSTIC_PERIOD_PARAM, 1.0,
          'period of the /diagnostics publication (latest status and its age), s',
          (0.05, 3600.0)),
)


class HealthNode(Node):
    """One bearing's health assessment."""

    def __init__(self, namespace=None):
        super().__init__('bearing_health', namespace=namespace)
        self.settings = declare_table(
            self, PARAMS, lambda vals: settings_from(vals, self.get_namespace()),
            self._apply_settings)
        self.diagnostic_name = f'{self.get_fully_qualified_name()}: {DIAGNOSTIC_TASK}'
        state_dir = self.settings.engine.state_dir
        if self.settings.mode == BASELINE_MODE:
            prior, model_note = self._load_prior(self.settings.rul_prior_path)
            if self.settings.model_path not in ('', 'none'):
                # a model given by hand is checked (a bad file is an error, not ignored)
                # but only the thesis modes use it
                self._load_model(self.settings.model_path)
                self.get_logger().warning('model_path is used by the thesis modes only')
            self.engine = BaselineMonitor(self.settings.monitor, prior)
            resumed = self.engine.resumed_windows
        else:
            model, model_note = self._load_model(self.settings.model_path)
            self.engine = HealthEngine(self.settings.engine, model)
            resumed = self.engine.baseline.count
        if self.engine.state_problem:
            self.get_logger().error(self.engine.state_problem)
        if self.engine.state_note:
            self.get_logger().warning(self.engine.state_note)
        self.get_logger().info(
            f"bearing '{self.engine.config.bearing_id}': mode {self.settings.mode}; "
            f'{model_note}; baseline '
            f"{'resumed, ' + str(resumed) + ' windows' if resumed else 'new'}"
            f"{'' if not state_dir else ' (state in ' + state_dir + ')'}")

        self.pub_health = self.create_publisher(
            DiagnosticStatus, topics.HEALTH, qos.HEALTH_QOS)
        self.pub_alarms = self.create_publisher(
            DiagnosticStatus, topics.ALARMS, qos.ALARMS_QOS)
        self.pub_diag = self.create_publisher(
            DiagnosticArray, topics.DIAGNOSTICS, qos.DIAGNOSTICS_QOS)
        self.sub = self.create_subscription(
            Float64MultiArray, topics.INDICES, self._on_indices, qos.INDICES_QOS)
        self.srv_relearn = self.create_service(
            Trigger, '~/relearn', lambda req, res: self._relearn(res, all_speeds=False))
        self.srv_relearn_all = self.create_service(
            Trigger, '~/relearn_all', lambda req, res: self._relearn(res, all_speeds=True))
        # Silence is measured on the steady clock: with use_sim_time a stopped /clock
        # must still end in STALE, and the jump from 0 to bag time must not cause one.
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.last_rx = self._steady.now()
        self.last_stale_pub = None
        self._latest = None             # (status, steady time made) for /diagnostics
        self.n_assessed = 0             # index vectors assessed / refused, for the closing line
        self.n_refused = 0
        self.timer = self.create_timer(self._timer_period(), self._on_timer, clock=self._steady)
        self.diag_timer = self.create_timer(self.settings.diagnostic_period_s,
                                            self._publish_diagnostics, clock=self._steady)

    # ------------------------------------------------------------------ parameters
    def _apply_settings(self, new, names):
        if not hasattr(self, 'engine'):
            return
        if isinstance(self.engine, BaselineMonitor):
            self.engine.config = new.monitor
            self.engine.verdict.config = replace(
                self.engine.verdict.config, raise_windows=new.monitor.verdict.raise_windows,
                clear_windows=new.monitor.verdict.clear_windows)
        else:
            self.engine.config = new.engine
        old, self.settings = self.settings, new
        if new.stale_after_s != old.stale_after_s:
            self.destroy_timer(self.timer)
            self.timer = self.create_timer(self._timer_period(), self._on_timer,
                                           clock=self._steady)
        if new.diagnostic_period_s != old.diagnostic_period_s:
            self.destroy_timer(self.diag_timer)
            self.diag_timer = self.create_timer(new.diagnostic_period_s,
                                                self._publish_diagnostics, clock=self._steady)

    def _load_prior(self, path):
        if path == 'none':
            return None, 'no remaining-life model'
        try:
            prior = load_prior(path)
        except (OSError, ValueError, KeyError) as exc:
            if path:
                raise
            self.get_logger().warning(f'no usable packaged remaining-life prior ({exc})')
            return None, 'no remaining-life model'
        return prior, f'remaining life from {path or packaged_prior_path()}'

    def _load_model(self, path):
        if path == 'none':
            return None, 'no model (rules only)'
        p = Path(path) if path else config_path(DEFAULT_MODEL)
        try:
            return HealthModel.load(p), f'model {p}'
        except (OSError, ValueError, KeyError) as exc:
            if path:
                raise
            self.get_logger().warning(f'no usable packaged model at {p} ({exc}); rules only')
            return None, 'no model (rules only)'

    def _timer_period(self):
        return max(0.05, min(1.0, self.settings.stale_after_s / 4.0))

    # ------------------------------------------------------------------ callbacks
    def _publish(self, result):
        status = report_to_status(result.report)
        self.pub_health.publish(status)
        self._latest = (status, self._steady.now())
        if result.changed:
            self.pub_alarms.publish(status)
            text = f'{result.report.name}: {result.report.message}'
            if int(result.report.level):
                self.get_logger().warning(text)
            else:
                self.get_logger().info(text)

    def _relearn(self, response, all_speeds):
        if not isinstance(self.engine, BaselineMonitor):
            response.success = False
            response.message = (f'relearning is served in threshold_mode {BASELINE_MODE}; '
                                f'this node runs {self.settings.mode}')
            return response
        response.success = True
        response.message = self.engine.relearn(all_speeds)
        self.get_logger().warning(f'{self.engine.config.bearing_id}: {response.message}')
        return response

    def _publish_diagnostics(self):
        """Publish the latest status as diagnostic_updater does: unique name, its age."""
        arr = DiagnosticArray()
        arr.header.stamp = self.get_clock().now().to_msg()
        if self._latest is None:
            st = DiagnosticStatus(level=DiagnosticStatus.STALE,
                                  message='Stale: no index vector assessed yet',
                                  hardware_id=self.engine.config.hardware_id,
                                  values=[KeyValue(key='verdict', value='stale')])
            age = (self._steady.now() - self.last_rx).nanoseconds * 1e-9
        else:
            status, made = self._latest
            st = DiagnosticStatus(level=status.level, message=status.message,
                                  hardware_id=status.hardware_id, values=list(status.values))
            age = (self._steady.now() - made).nanoseconds * 1e-9
        st.name = self.diagnostic_name
        st.values.append(KeyValue(key=AGE_KEY, value=f'{age:.3f}'))
        arr.status = [st]
        self.pub_diag.publish(arr)

    def _on_indices(self, msg):
        self.last_rx = self._steady.now()
        self.last_stale_pub = None
        try:
            indices = msg_to_indices(msg)
        except ValueError as exc:
            self.n_refused += 1
            self.get_logger().error(f'index vector refused: {exc}', throttle_duration_sec=10.0)
            return
        try:
            result = self.engine.update(indices)
        except Exception as exc:  # noqa: BLE001 - one bad vector must not end the node
            self.n_refused += 1
            self.get_logger().error(f'index vector not assessed: {type(exc).__name__}: {exc}',
                                    throttle_duration_sec=10.0)
            return
        self.n_assessed += 1
        self._publish(result)

    def close(self):
        """Log the closing statistics (the shell calls it before shutdown)."""
        last = 'none' if self._latest is None else self._latest[0].message
        self.get_logger().info(
            f"bearing '{self.engine.config.bearing_id}': {self.n_assessed} index vectors "
            f'assessed, {self.n_refused} refused; last status: {last}')

    def _on_timer(self):
        now = self._steady.now()
        stale_after = self.settings.stale_after_s
        silence = (now - self.last_rx).nanoseconds * 1e-9
        if silence < stale_after:
            return
        if (self.last_stale_pub is not None
                and (now - self.last_stale_pub).nanoseconds * 1e-9 < stale_after):
            return
        self.last_stale_pub = now
        self._publish(self.engine.stale(silence))


def distinct_identities(nodes):
    """
    Refuse bearings of one process that would share an identity or a state file.

    The state file name is the identity made file-name safe (:func:`state_path`), so
    ``/m1/de`` and ``/m1_de`` would overwrite each other's baseline.

    Raises
    ------
    ValueError
        Naming both bearings and what they share.

    """
    seen = {}
    for node in nodes:
        config = node.engine.config
        keys = [('identity', config.bearing_id)]
        if config.state_dir:
            keys.append(('state file', str(state_path(config.state_dir, config.bearing_id))))
        for key in keys:
            other = seen.setdefault(key, node)
            if other is not node:
                raise ValueError(
                    f'{other.get_fully_qualified_name()} and {node.get_fully_qualified_name()} '
                    f'would share the {key[0]} {key[1]!r}: give one a distinct bearing_id')


def main(args=None):
    return run_node(HealthNode, args, bearings=True, prepare=distinct_identities,
                    executor='events')


if __name__ == '__main__':
    sys.exit(main())
