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

"""The health node as a separate process: statuses per window, STALE, alarms, kill -9 + resume."""

import math
import os
import sys
import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from bearing_msgs_py import qos, rosenv, topics  # noqa: E402, I100
from bearing_msgs_py.convert import indices_to_msg, level_to_int  # noqa: E402
from bearing_msgs_py.health import Level  # noqa: E402
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus  # noqa: E402
from rclpy.executors import SingleThreadedExecutor  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402


class Probe:
    """Publishes index vectors and records what the health node sends, in the test process."""

    def __init__(self, domain_id, namespace=''):
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=domain_id)
        self.node = rclpy.create_node('health_probe', namespace=namespace, context=self.ctx)
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.pub = self.node.create_publisher(Float64MultiArray, topics.INDICES, qos.INDICES_QOS)
        self.health, self.alarms, self.diag = [], [], []
        self.node.create_subscription(DiagnosticStatus, topics.HEALTH,
                                      self.health.append, qos.HEALTH_QOS)
        self.node.create_subscription(DiagnosticStatus, topics.ALARMS,
                                      self.alarms.append, qos.ALARMS_QOS)
        self.node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS,
                                      self.diag.append, qos.DIAGNOSTICS_QOS)

    def spin_until(self, cond, timeout):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            self.ex.spin_once(timeout_sec=0.05)
            if cond():
                return True
        return False

    def send(self, nie, cd, macw, t, status=0.0):
        self.pub.publish(indices_to_msg({'nie': nie, 'cd': cd, 'macw': macw,
                                         'window_end_s': t, 'status': status,
                                         'fault_location': 2.0, 'speed_rpm': 1500.0}))

    def send_until(self, cond, timeout, *args, **kw):
        """
        Send until ``cond`` holds.

        Send one vector, re-sending every second until ``cond`` (a first message can be lost
        while discovery completes on a loaded machine; INDICES is volatile).
        """
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            self.send(*args, **kw)
            if self.spin_until(cond, 1.0):
                return True
        return False

    def close(self):
        self.ex.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.ctx)


@pytest.fixture
def domain():
    lease = rosenv.DomainLease()
    yield lease.domain_id
    lease.release()


def _start(domain_id, state_dir):
    env = rosenv.isolated_env(domain_id, extra={'PYTHONPATH': os.pathsep.join(sys.path)})
    args = ['--ros-args', '-p', 'bearing_id:=test_bearing', '-p', 'hardware_id:=acc42',
            '-p', 'stale_after_s:=1.5', '-p', 'debounce_windows:=1',
            '-p', f'state_dir:={state_dir}',
            '-p', 'threshold_mode:=relative', '-p', 'baseline_s:=3.0', '-p', 'model_path:=none']
    return rosenv.NodeProcess('bearing_health', 'health', args=args, env=env,
                              module='bearing_health.health_node')


def _level(msg):
    return Level(level_to_int(msg.level))


def test_node_statuses_stale_alarms_and_resume_after_kill9(domain, tmp_path, monkeypatch):
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    monkeypatch.setenv('ROS_DOMAIN_ID', str(domain))
    probe = Probe(domain)
    node = _start(domain, tmp_path)
    try:
        assert node.wait_for_output('mode relative', timeout=30), node.output()
        assert probe.spin_until(lambda: probe.pub.get_subscription_count() > 0, 20), node.output()
        # normal windows (Table 7.1 Test 1 normal values), one per second of window time
        # (a STALE may come first: nothing was sent for stale_after_s during discovery)
        windows = lambda: [m for m in probe.health if _level(m) != Level.STALE]  # noqa: E731
        for i in range(5):
            assert probe.send_until(lambda: len(windows()) > i, 10, 0.6,
                                    8.2, 0.7, float(i)), node.output()
        assert all(_level(m) == Level.OK for m in windows())
        first = windows()[0]
        assert first.name == 'test_bearing' and first.hardware_id == 'acc42'
        assert {kv.key for kv in first.values} >= {'nie', 'nie_baseline', 'nie_threshold',
                                                   'nie_forecast', 'diagnosis_level',
                                                   'suspected_location', 'rul'}
        assert probe.spin_until(lambda: len(probe.diag) >= 5, 8)
        assert probe.diag[-1].status[0].name == '/bearing_health: bearing health'
        # damage (Test 1 end values) -> ERROR, announced once on the alarm topic
        n_alarms = len(probe.alarms)
        probe.send(2.3, 5.3, 2.5, 5.0)
        assert probe.spin_until(lambda: _level(probe.health[-1]) == Level.ERROR, 5), node.output()
        assert probe.health[-1].message.startswith('Damage: outer race suspected')
        probe.send(2.3, 5.3, 2.5, 6.0)
        assert probe.spin_until(lambda: len(windows()) >= 7, 5)
        probe.spin_until(lambda: False, 0.3)
        assert len(probe.alarms) == n_alarms + 1 and _level(probe.alarms[-1]) == Level.ERROR
        # silence -> STALE
        assert probe.spin_until(lambda: _level(probe.health[-1]) == Level.STALE, 6), node.output()
        assert probe.spin_until(lambda: _level(probe.alarms[-1]) == Level.STALE, 2)
        # a sensor-fault window -> WARN with the reason, no verdict
        probe.send(float('nan'), 8.2, 0.7, 7.0, status=2.0)
        assert probe.spin_until(lambda: _level(probe.health[-1]) == Level.WARN, 5)
        assert 'flatline' in probe.health[-1].message and 'Damage' not in probe.health[-1].message
        baseline = {kv.key: kv.value for kv in windows()[6].values}['nie_baseline']

        # kill -9 and restart: the learned baseline comes back from the state file
        node.kill9()
        rosenv.remove_orphan_shm()
        node = _start(domain, tmp_path)
        assert node.wait_for_output('baseline resumed', timeout=30), node.output()
        assert probe.spin_until(lambda: probe.pub.get_subscription_count() > 0, 20), node.output()
        probe.health.clear()
        assert probe.send_until(lambda: any(_level(m) == Level.ERROR for m in probe.health), 15,
                                2.3, 5.3, 2.5, 100.0), node.output()
        vals = {kv.key: kv.value for kv in [
            m for m in probe.health if _level(m) == Level.ERROR][-1].values}
        assert vals['nie_baseline'] == baseline and vals['baseline_state'].startswith('learned')
        assert not math.isnan(float(vals['nie_threshold'].split()[-1]))
    finally:
        node.stop()
        probe.close()


def test_node_refuses_bad_parameters(domain, tmp_path):
    env = rosenv.isolated_env(domain, extra={'PYTHONPATH': os.pathsep.join(sys.path)})
    node = rosenv.NodeProcess('bearing_health', 'health', env=env,
                              module='bearing_health.health_node',
                              args=['--ros-args', '-p', 'threshold_mode:=fuzzy',
                                    '-p', f'state_dir:={tmp_path}'])
    try:
        deadline = time.monotonic() + 30
        while node.alive() and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not node.alive()
        assert "threshold_mode must be one of 'baseline', 'thesis', 'relative'" in node.output()
    finally:
        node.stop()


def test_parameter_validation_reasons():
    from bearing_health.health_node import PARAMS
    from bearing_health.settings import settings_from
    from bearing_msgs_py.params import defaults
    base = defaults(PARAMS)

    def reason(**change):
        try:
            settings_from({**base, **change}, '/')
        except ValueError as exc:
            return str(exc)
        return ''

    assert reason() == ''
    assert reason(trend_windows=6) == ''
    for name, bad, word in (('stale_after_s', -1.0, 'stale_after_s'),
                            ('stale_after_s', float('nan'), 'stale_after_s'),
                            ('debounce_windows', 0, 'debounce_windows'),
                            ('trend_windows', 0, 'trend_windows'),
                            ('baseline_s', -5.0, 'baseline_s'),
                            ('diagnostic_updater.period', 0.0, 'diagnostic_updater.period')):
        assert word in reason(**{name: bad}), (name, bad, reason(**{name: bad}))
    assert 'threshold_mode' in reason(threshold_mode='fuzzy')
    for name, bad in (('false_alarm_rate', 0.7), ('speed_bin_rel', 1.5),
                      ('baseline_min_windows', 3), ('raise_windows', 0), ('clear_windows', 0)):
        assert 'verdict parameters' in reason(**{name: bad}), (name, bad)


def test_identity_defaults_to_the_namespace():
    from bearing_health.health_node import PARAMS
    from bearing_health.settings import settings_from
    from bearing_msgs_py.params import defaults
    vals = defaults(PARAMS)
    root = settings_from(vals, '/').engine
    assert (root.bearing_id, root.hardware_id) == ('bearing', 'bearing')
    ns = settings_from(vals, '/pump7/drive_end').engine
    assert (ns.bearing_id, ns.hardware_id) == ('pump7/drive_end', 'pump7/drive_end')
    given = settings_from({**vals, 'bearing_id': 'fan', 'hardware_id': 'acc9'}, '/pump7').engine
    assert (given.bearing_id, given.hardware_id) == ('fan', 'acc9')


def test_namespaced_node_has_its_own_identity_state_file_and_diagnostic_name(domain, tmp_path):
    """Two namespaces never share a state file; /diagnostics reaches a late joiner in ~1 s."""
    ns = '/pump7/drive_end'
    env = rosenv.isolated_env(domain, extra={'PYTHONPATH': os.pathsep.join(sys.path)})
    args = ['--ros-args', '-r', f'__ns:={ns}', '-p', 'baseline_s:=3.0', '-p', 'model_path:=none',
            '-p', f'state_dir:={tmp_path}']
    probe = Probe(domain, namespace=ns)
    node = rosenv.NodeProcess('bearing_health', 'health', env=env,
                              module='bearing_health.health_node', args=args)
    try:
        assert probe.spin_until(lambda: probe.pub.get_subscription_count() > 0, 30), node.output()
        for i in range(6):
            assert probe.send_until(lambda: len(probe.health) > i, 10, 0.6, 8.2, 0.7, float(i)), \
                node.output()
        status = probe.health[-1]
        assert (status.name, status.hardware_id) == ('pump7/drive_end', 'pump7/drive_end')
        assert (tmp_path / 'pump7_drive_end.health_state.json').is_file()
        assert not (tmp_path / 'bearing.health_state.json').exists()
        # a subscriber that joins now gets the latest status within about one period
        late = []
        probe.node.create_subscription(DiagnosticArray, topics.DIAGNOSTICS, late.append,
                                       qos.DIAGNOSTICS_QOS)
        # (period 1 s, plus the discovery of the new subscription)
        assert probe.spin_until(lambda: late, 3.0)
        st = late[0].status[0]
        assert st.name == f'{ns}/bearing_health: bearing health', st.name
        assert st.hardware_id == 'pump7/drive_end' and st.message == status.message
        values = {kv.key: kv.value for kv in st.values}
        assert 0.0 <= float(values['age_s']) < 60.0
        node.stop()
        # another identity whose file name would be the same never loads that state
        other = rosenv.NodeProcess(
            'bearing_health', 'health', env=env, module='bearing_health.health_node',
            args=['--ros-args', '-p', 'bearing_id:=pump7_drive_end', '-p', 'model_path:=none',
                  '-p', f'state_dir:={tmp_path}'])
        try:
            assert other.wait_for_output('baseline', timeout=30), other.output()
            assert 'baseline new' in other.output() and 'resumed' not in other.output()
            assert 'belongs to bearing' in other.output(), other.output()
        finally:
            other.stop()
    finally:
        node.stop()
        probe.close()


def test_node_loads_the_installed_model(domain, tmp_path):
    from bearing_health.health_model import config_path, DEFAULT_MODEL
    if not config_path(DEFAULT_MODEL).exists():
        pytest.skip('no packaged model file')
    env = rosenv.isolated_env(domain, extra={'PYTHONPATH': os.pathsep.join(sys.path)})
    node = rosenv.NodeProcess('bearing_health', 'health', env=env,
                              module='bearing_health.health_node',
                              args=['--ros-args', '-p', f'state_dir:={tmp_path}', '-p',
                                    'threshold_mode:=thesis'])
    try:
        assert node.wait_for_output(
            f'model {config_path(DEFAULT_MODEL)}', timeout=30), node.output()
    finally:
        node.stop()


def test_node_default_mode_loads_the_installed_remaining_life_prior(domain, tmp_path):
    from bearing_health.degradation import packaged_prior_path
    env = rosenv.isolated_env(domain, extra={'PYTHONPATH': os.pathsep.join(sys.path)})
    node = rosenv.NodeProcess('bearing_health', 'health', env=env,
                              module='bearing_health.health_node',
                              args=['--ros-args', '-p', f'state_dir:={tmp_path}'])
    try:
        assert node.wait_for_output(f'mode baseline; remaining life from {packaged_prior_path()}',
                                    timeout=30), node.output()
    finally:
        node.stop()


def _relearn(probe, service):
    from std_srvs.srv import Trigger
    client = probe.node.create_client(Trigger, service)
    assert client.wait_for_service(timeout_sec=20), service
    return rosenv.answer(lambda: client.call_async(Trigger.Request()),
                         lambda: probe.ex.spin_once(timeout_sec=0.05))


def test_relearn_services_forget_the_baseline_in_the_default_mode(domain, tmp_path, monkeypatch):
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    monkeypatch.setenv('ROS_DOMAIN_ID', str(domain))
    probe = Probe(domain)
    env = rosenv.isolated_env(domain, extra={'PYTHONPATH': os.pathsep.join(sys.path)})
    node = rosenv.NodeProcess('bearing_health', 'health', env=env,
                              module='bearing_health.health_node',
                              args=['--ros-args', '-p', f'state_dir:={tmp_path}',
                                    '-p', 'baseline_s:=0.0', '-p', 'baseline_min_windows:=4',
                                    '-p', 'rul_prior_path:=none'])
    rng = np.random.default_rng(3)

    def window(t):
        rms = 0.8 * np.exp(rng.normal(0, 0.03))
        return indices_to_msg({'window_end_s': t, 'window_s': 1.0, 'speed_rpm': 1500.0,
                               'status': 0.0, 'rms': rms, 'peak': 4 * rms,
                               'kurtosis': 3.0 * np.exp(rng.normal(0, 0.03))})

    def verdicts():
        return [{kv.key: kv.value for kv in m.values}.get('verdict') for m in probe.health]

    def send(t, want):
        deadline = time.monotonic() + 15
        n = len(probe.health)
        while time.monotonic() < deadline:
            probe.pub.publish(window(t))
            if probe.spin_until(lambda: len(probe.health) > n and verdicts()[-1] != 'stale', 1):
                return verdicts()[-1] == want
        return False

    try:
        assert node.wait_for_output('mode baseline', timeout=30), node.output()
        assert probe.spin_until(lambda: probe.pub.get_subscription_count() > 0, 20), node.output()
        assert send(1.0, 'learning'), (verdicts(), node.output())
        for t in range(2, 6):               # the baseline is learned from 4 windows
            send(float(t), 'normal')
        assert send(6.0, 'normal'), (verdicts(), node.output())
        r = _relearn(probe, '/bearing_health/relearn')
        assert r.success and r.message == ('forgot the baseline of 1500 rpm; learning from the '
                                           'next window'), r.message
        assert send(7.0, 'learning'), verdicts()
        assert 'forgot the baseline of 1500 rpm' in node.output()
        r = _relearn(probe, '/bearing_health/relearn_all')
        assert r.success and r.message.startswith('forgot the baseline of every speed'), r.message
    finally:
        node.stop()
        probe.close()
    probe = Probe(domain)
    node = _start(domain, tmp_path / 'thesis')
    try:
        assert node.wait_for_output('mode relative', timeout=30), node.output()
        r = _relearn(probe, '/bearing_health/relearn')
        assert not r.success and r.message == ('relearning is served in threshold_mode '
                                               'baseline; this node runs relative'), r.message
    finally:
        node.stop()
        probe.close()
