"""
Robustness of time handling.

Robustness, time: use_sim_time with /clock from the bag player, a bag
that loops (time jumps backwards), and a clock that stops.

A looping bag must restart the windows (the window cut by the jump is reported as
TIME_JUMP, no index from it) and the health trend must restart rather than fit a
slope across the jump; a stopped clock (the player killed) must end in STALE.
"""

import math
from pathlib import Path
import time

from bearing_features.window import WindowAssembler, WindowConfig
from bearing_health.engine import EngineConfig, HealthEngine
from bearing_health.rules import ThresholdConfig
from bearing_msgs_py import rosenv
from bearing_msgs_py.health import Level
from bearing_msgs_py.schema import WindowStatus
import numpy as np
import pytest

BAGS = Path(__file__).resolve().parents[1] / 'bags'


def test_a_loop_mid_window_is_a_time_jump_and_the_windows_restart():
    fs = 1000.0
    t = 50.0 + np.arange(int(15 * fs)) / fs                # 15 s, then the same 15 s again
    x = np.random.default_rng(0).normal(size=t.size)
    asm = WindowAssembler(WindowConfig(window_s=10.0))
    out = asm.push(t, x) + asm.push(t, x)
    assert [w.status for w in out] == [WindowStatus.OK, WindowStatus.TIME_JUMP, WindowStatus.OK]
    assert out[1].t_start == pytest.approx(60.0) and out[2].t_start == pytest.approx(50.0)
    assert asm.n_restarts == 1


def test_the_health_trend_restarts_when_window_time_goes_back():
    eng = HealthEngine(EngineConfig(thresholds=ThresholdConfig(mode='relative'), baseline_s=20.0))
    for t in (10.0, 20.0, 30.0, 40.0):
        eng.update({'status': 0.0, 'nie': 1 + 0.001 * t, 'cd': 5.0,
                   'macw': 1.0, 'window_end_s': t, 'window_s': 10.0})
    rep = eng.update({'status': 0.0, 'nie': 1.01, 'cd': 5.0, 'macw': 1.0, 'window_end_s': 10.0,
                      'window_s': 10.0}).report
    assert rep.values['time_jump'] == 'window time went backwards: trend restarted'
    assert rep.values['nie_trend'].endswith(
        '(0/h)'), rep.values['nie_trend']   # no slope across the jump
    assert eng.baseline.done and rep.level == Level.OK


@pytest.mark.skipif(not (BAGS / 'healthy' / 'metadata.yaml').exists(),
                    reason='fixture bags missing: run python tools/make_fixtures.py')
def test_looping_bag_on_sim_time_restarts_windows_and_a_stopped_clock_gives_stale(tmp_path):
    from pipeline_harness import Pipeline

    # 20 s bag, 7.5 s windows: [0, 7.5) [7.5, 15) OK, [15, 20) cut by the loop -> TIME_JUMP.
    with Pipeline() as p:
        p.start('health', {'state_dir': str(tmp_path), 'threshold_mode': 'relative',
                           'baseline_s': 7.5, 'debounce_windows': 1, 'stale_after_s': 4.0,
                           'use_sim_time': True})
        p.start('features', {'window_s': 7.5, 'use_sim_time': True})
        assert p.nodes['features'].wait_for_output('waiting for', 90), p.logs()
        player = rosenv.NodeProcess('bearing_sim', 'bag_player', env=p.env, args=[
            str(BAGS / 'healthy'), '--loop', '--clock', '--rate', '2',
            '--wait-for-subscribers', '30'])
        try:
            got = p.monitor.wait_for(lambda s: len(s.indices) >= 4, 120)
            assert got, \
                f'{len(p.monitor.seen.indices)} index vectors\n{p.logs()}\n{player.output()}'
            assert 'looping' in player.output()
        finally:
            player.kill9()                  # the clock stops, nothing more arrives
        t_stop = time.monotonic()
        assert p.monitor.wait_for(lambda s: s.health and s.health[-1].level == Level.STALE, 30), \
            [r.message for r in p.monitor.seen.health]
        stale_after = time.monotonic() - t_stop
        indices = list(p.monitor.seen.indices)
        health = [r for r in p.monitor.seen.health if r.level != Level.STALE]
    status = [WindowStatus(int(v['status'])) for v in indices]
    assert status[:4] == [WindowStatus.OK, WindowStatus.OK,
                          WindowStatus.TIME_JUMP, WindowStatus.OK], status
    jump = indices[2]
    assert all(math.isnan(jump[k])
               for k in ('nie', 'cd', 'macw'))                 # no index from it
    # the windows restarted
    assert indices[3]['window_end_s'] < indices[1]['window_end_s']
    assert all(math.isfinite(v['nie']) for v, s in zip(indices, status) if s == WindowStatus.OK)
    assert health[2].message.startswith('Sensor fault: time jumped backwards'), [
                                        r.message for r in health]
    assert all(r.level == Level.OK for i, r in enumerate(
        health[:4]) if i != 2), [r.message for r in health]
    assert stale_after < 30


# Known intermittent: failed once (fresh-clone CI, 2026-12-25: the feature node was reading
# samples, the monitor had fewer than 2 index vectors after 60 s; the player's output was not
# kept), passed in 9 runs since, 6 of them beside a busy core. The failure message now says
# what the player and the monitor saw; the rerun stays until the cause is known, and a rerun
# must pass every assertion in full.
@pytest.mark.flaky(reruns=1)
@pytest.mark.skipif(not (BAGS / 'healthy' / 'metadata.yaml').exists(),
                    reason='fixture bags missing: run python tools/make_fixtures.py')
def test_a_bag_played_at_ten_times_its_rate_loses_nothing():
    # Regression: the player gave subscribers a fixed 1 s after the last message; the
    # feature node, seconds behind after a 10x burst, lost the last 12 430 samples
    # (2.1 s) and one window. Now the player waits until every sample is acknowledged.
    import re

    from pipeline_harness import Pipeline
    with Pipeline() as p:
        p.start('features', {'window_s': 10.0})
        assert p.nodes['features'].wait_for_output('waiting for', 90), p.logs()
        played = p.play(BAGS / 'healthy', '--rate', '10', '--topics', 'bearing/accel')
        assert p.monitor.wait_for(lambda s: len(s.indices) >= 2, 60), (
            f'{len(p.monitor.seen.indices)} index vectors seen\n--- player ---\n'
            f'{played[-1500:]}\n{p.logs()}')
        p.nodes['features'].stop()
        log = p.nodes['features'].output()
        indices = list(p.monitor.seen.indices)
    received = int(re.findall(r'features: (\d+) samples received', log)[-1])
    assert received == 120000, log[-500:]                 # every sample of the 20 s, 6 kHz bag
    assert [v['status'] for v in indices] == [0.0, 0.0]
