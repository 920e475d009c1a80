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


"""The contract's Fast DDS profile: loopback only, and only when the deployment has none."""

import xml.etree.ElementTree as ET

from bearing_msgs_py import dds_profile
import pytest

NS = {'p': 'http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles'}
PROFILE_VAR = dds_profile.PROFILE_ENVS[0]


def _tree():
    return ET.parse(dds_profile.profile_path()).getroot()


def test_every_transport_of_the_profile_is_loopback():
    root = _tree()
    transports = root.findall('p:transport_descriptors/p:transport_descriptor', NS)
    kinds = {t.findtext('p:transport_id', namespaces=NS): t.findtext('p:type', namespaces=NS)
             for t in transports}
    assert set(kinds.values()) == {'SHM', 'UDPv4'}, kinds
    for t in transports:
        if t.findtext('p:type', namespaces=NS) == 'UDPv4':
            allowed = [a.text for a in t.findall('p:interfaceWhiteList/p:address', NS)]
            assert allowed == ['127.0.0.1'], allowed
    participant = root.find('p:participant', NS)
    assert participant.get('is_default_profile') == 'true'
    rtps = participant.find('p:rtps', NS)
    # only the profile's transports: the built-in ones would add every interface
    assert rtps.findtext('p:useBuiltinTransports', namespaces=NS) == 'false'
    used = [e.text for e in rtps.findall('p:userTransports/p:transport_id', NS)]
    assert sorted(used) == sorted(kinds)
    builtin = rtps.find('p:builtin', NS)
    assert builtin.find('p:metatrafficMulticastLocatorList', NS) is None
    for lst in ('metatrafficUnicastLocatorList', 'initialPeersList'):
        addrs = [a.text for a in builtin.findall(f'p:{lst}/p:locator/p:udpv4/p:address', NS)]
        assert addrs == ['127.0.0.1'], (lst, addrs)
    assert not root.findall('.//p:udpv6', NS) and not root.findall('.//p:tcpv4', NS)


def test_the_shared_memory_queue_holds_more_than_the_default():
    shm = [t for t in _tree().findall('p:transport_descriptors/p:transport_descriptor', NS)
           if t.findtext('p:type', namespaces=NS) == 'SHM'][0]
    capacity = int(shm.findtext('p:port_queue_capacity', namespaces=NS))
    segment = int(shm.findtext('p:segment_size', namespaces=NS))
    assert capacity > 512                 # Fast DDS's default: 21 ms of a 24 kHz stream
    assert segment >= 200 * capacity      # room for the messages the queue references


def _seconds(element):
    return int(element.findtext('p:sec', namespaces=NS)) + int(
        element.findtext('p:nanosec', default='0', namespaces=NS)) * 1e-9


def test_a_crashed_peer_is_dropped_within_seconds():
    # Until a crashed reader's lease runs out, each sample sent to it re-creates its dead
    # shared-memory port: a 24 kHz writer fell 20 s behind with Fast DDS's 20 s lease
    # (docs/dds_profile.md, "A reader that dies").
    disc = _tree().find('p:participant/p:rtps/p:builtin/p:discovery_config', NS)
    lease = _seconds(disc.find('p:leaseDuration', NS))
    announce = _seconds(disc.find('p:leaseAnnouncement', NS))
    assert 0 < lease <= 5.0, lease
    assert 0 < 3 * announce <= lease, (announce, lease)   # three announcements may be late


@pytest.mark.parametrize('rng', [None, '', 'LOCALHOST'])
def test_the_profile_is_used_when_the_deployment_configured_nothing(rng, tmp_path):
    env = {} if rng is None else {dds_profile.RANGE_ENV: rng}
    changes = dds_profile.profile_changes(env, cwd=tmp_path)
    assert changes == {PROFILE_VAR: str(dds_profile.profile_path()),
                       dds_profile.RANGE_ENV: 'SYSTEM_DEFAULT'}
    assert dds_profile.profile_path().is_file()


@pytest.mark.parametrize('env', [
    {'FASTRTPS_DEFAULT_PROFILES_FILE': '/etc/plant/fastdds.xml'},
    {'FASTDDS_DEFAULT_PROFILES_FILE': '/etc/plant/fastdds.xml'},
    {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET'},
    {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'OFF'},
    {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SYSTEM_DEFAULT'},
    {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST', 'ROS_STATIC_PEERS': '10.0.0.2'},
    {'ROS_DISCOVERY_SERVER': '127.0.0.1:11811'},
    {'ROS_LOCALHOST_ONLY': '1'},
    {'RMW_IMPLEMENTATION': 'rmw_cyclonedds_cpp'},
], ids=lambda e: '+'.join(e))
def test_what_the_deployment_set_wins(env, tmp_path):
    assert dds_profile.profile_changes(env, cwd=tmp_path) == {}


def test_a_profile_file_in_the_working_folder_wins(tmp_path):
    (tmp_path / dds_profile.CWD_PROFILE).write_text('<profiles/>')
    assert dds_profile.profile_changes({}, cwd=tmp_path) == {}


def test_use_profile_sets_the_environment_it_is_given(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    env = {dds_profile.RANGE_ENV: 'LOCALHOST'}
    assert dds_profile.use_profile(env) == str(dds_profile.profile_path())
    assert env[dds_profile.RANGE_ENV] == 'SYSTEM_DEFAULT'
    own = {PROFILE_VAR: '/etc/plant/fastdds.xml'}
    assert dds_profile.use_profile(own) is None
    assert own == {PROFILE_VAR: '/etc/plant/fastdds.xml'}


def _default_writer():
    writer = [w for w in _tree().findall('p:data_writer', NS)
              if w.get('is_default_profile') == 'true']
    assert len(writer) == 1
    return writer[0]


def test_writers_ask_for_acknowledgements_before_the_sample_history_fills():
    from bearing_msgs_py import qos
    hb = _default_writer().find('p:times/p:heartbeatPeriod', NS)
    period = int(hb.findtext('p:sec', namespaces=NS)) + int(
        hb.findtext('p:nanosec', namespaces=NS)) * 1e-9
    # samples published between two heartbeats at the highest rate the pipeline carries
    assert 0 < period and 25600 * period < qos.SAMPLES_DEPTH / 10


def test_writers_grow_their_lists_of_unacknowledged_samples_in_large_steps():
    # Fast DDS grows a writer's per-reader list by extra_samples entries, copying it whole;
    # with steps of 1 a reader behind by a full sample history made every publish copy it
    from bearing_msgs_py import qos
    extra = int(_default_writer().findtext('p:topic/p:resourceLimitsQos/p:extra_samples',
                                           namespaces=NS))
    # a full history copied at most once per 1 % of it: about 100 entries per publish
    assert 100 * extra >= qos.SAMPLES_DEPTH
