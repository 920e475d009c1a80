"""Diagnosis measures (§6.2), the Table 6.1 split, the numpy baselines and the model file."""

import json

import numpy as np
import pytest

from bearing_health.baselines import Mlp, Rbf
from bearing_health.dataset import N_TRAIN, TABLE_6_1, train_mask
from bearing_health.diagnosis import grading_errors
from bearing_health.model import DEFAULT_MODEL, HealthModel, config_path, grade_to_level


def test_grade_bands_of_section_6_2():
    # fault free = 1, small = 2, large = 3, each +-0.5
    assert grade_to_level(np.array([0.2, 1.49, 1.5, 2.49, 2.5, 4.0])).tolist() == [1, 1, 2, 2, 3, 3]


def test_false_alarm_and_false_grading_definitions():
    true = [1, 1, 2, 2, 3, 3]
    pred = [1.0, 2.2, 1.1, 2.9, 2.1, 3.0]
    # normal->damaged (1) and damaged->normal (1) are false alarms; 2->3 and 3->2 are false gradings
    assert grading_errors(true, pred) == (2, 2)


def test_table_6_1_protocol_and_split():
    # Table 6.1 as printed: 4 x 40 normal + 24 x 15 fault vectors = 520 (the text says 560)
    assert sum(c for *_, c in TABLE_6_1) == 520
    fault, sev, rpm = [], [], []
    for f, s, r, c in TABLE_6_1:
        fault += [f] * c
        sev += [s] * c
        rpm += [r] * c
    m = train_mask(np.array(fault), np.array(sev), np.array(rpm))
    assert m.sum() == N_TRAIN == 120
    assert np.sum(m & (np.array(fault) == 'none')) == 36


@pytest.mark.parametrize('net, bound', [(Mlp(epochs=2000), 0.3), (Rbf(n_centres=12, epochs=100), 0.6)])
def test_baselines_learn_a_smooth_function(net, bound):
    # both must beat the constant predictor (relative error 1) clearly; the RBF with its
    # unit input weights is the weaker mapper, as §6.2 finds
    rng = np.random.default_rng(0)
    x = rng.uniform(-1, 1, (200, 3))
    y = 1 + x[:, 0] ** 2 + 0.5 * x[:, 1]
    pred = net.fit(x, y).predict(x)
    assert np.sqrt(np.mean((pred - y) ** 2)) < bound * np.std(y)


def test_packaged_model_is_small_json_and_loads():
    path = config_path(DEFAULT_MODEL)
    if not path.exists():
        pytest.skip(f'{path} not built yet (run the train script)')
    assert path.stat().st_size < 10_000          # brief: a few kB
    d = json.loads(path.read_text())
    assert d['schema'] == 'bearing_health.model'
    m = HealthModel.load(path)
    assert m.diagnosis is not None and set(m.forecaster.models) == {'nie', 'cd', 'macw'}
    # the packaged diagnosis grades baseline-relative indices (chosen by cross-validation)
    assert m.relative
    one = {'nie': 1.0, 'cd': 1.0, 'macw': 1.0}     # a unit baseline: the inputs are the ratios
    lo, hi = m.diagnosis.x_min, m.diagnosis.x_max
    mid = (lo + hi) / 2
    assert m.grade(*mid, bearing='skf-6204', speed_rpm=1500.0, baseline=one) is not None
    assert m.grade(*mid, bearing='skf-6204', speed_rpm=1500.0) is None              # no baseline yet
    assert m.grade(*(hi * 10 + 1), bearing='SKF 6204', baseline=one) is None      # outside the input box
    just_out = hi + 0.02 * (hi - lo)
    assert m.grade(*just_out, bearing='SKF 6204', baseline=one) is None
    assert m.grade(*just_out, bearing='SKF 6204', baseline=one, margin=0.1) is not None   # the engine's margin
    assert m.grade(*mid, bearing='NTN UC205', baseline=one) is None                # another bearing type
    assert m.grade(*mid, bearing=None, baseline=one) is None                       # unknown bearing
    assert m.grade(*mid, bearing='SKF 6204', speed_rpm=300.0, baseline=one) is None   # outside 900-1800 rpm
    assert m.grade(*mid, bearing='SKF 6204', window_s=10.0, baseline=one) is not None
    assert m.grade(*mid, bearing='SKF 6204', window_s=2.0, baseline=one) is None      # trained on 10 s windows


def _speed_dependent_classes(rng, n_per=30):
    # Grade g at speed s: every index scales with speed, the fault multiplies it by
    # (1 + 0.6 (g - 1)); on the raw values the classes overlap across speeds.
    x, g, rpm = [], [], []
    for s in (900.0, 1800.0):
        for grade in (1, 2, 3):
            scale = (s / 900.0) * (1.0 + 0.6 * (grade - 1))
            x.append(scale * (1.0 + 0.03 * rng.standard_normal((n_per, 3))))
            g += [grade] * n_per
            rpm += [s] * n_per
    return np.vstack(x), np.array(g, dtype=float), np.array(rpm)


def test_relative_inputs_divide_by_the_healthy_mean_at_the_nearest_speed():
    from bearing_health.diagnosis import healthy_baselines, relative_inputs
    x = np.array([[2.0, 4.0, 6.0], [4.0, 8.0, 12.0], [3.0, 3.0, 3.0]])
    base = healthy_baselines(x, [1, 1, 2], [900.0, 1800.0, 900.0])
    assert set(base) == {900.0, 1800.0}
    rel = relative_inputs([[4.0, 4.0, 6.0], [8.0, 8.0, 12.0]], [950.0, 1700.0], base)
    np.testing.assert_allclose(rel, [[2.0, 1.0, 1.0], [2.0, 1.0, 1.0]])
    with pytest.raises(ValueError, match='healthy'):
        healthy_baselines(x, [2, 2, 3], [900.0, 900.0, 900.0])


def test_relative_diagnosis_separates_speed_dependent_classes_and_survives_the_model_file():
    from bearing_health.anfis import Anfis
    from bearing_health.diagnosis import DiagnosisConfig, cross_validate, predict_diagnosis, train_diagnosis
    rng = np.random.default_rng(3)
    x, g, rpm = _speed_dependent_classes(rng)
    xt, gt, rpmt = _speed_dependent_classes(rng)
    rel = DiagnosisConfig(n_mfs=2, inputs='relative')
    net = train_diagnosis(x, g, rel, speed_rpm=rpm)
    assert grading_errors(gt, predict_diagnosis(net, xt, rpmt)) == (0, 0)
    again = Anfis.from_dict(json.loads(json.dumps(net.to_dict())))
    np.testing.assert_allclose(predict_diagnosis(again, xt, rpmt), predict_diagnosis(net, xt, rpmt))
    fa, fg = cross_validate(x, g, rpm, rel)
    fa_abs, fg_abs = cross_validate(x, g, rpm, DiagnosisConfig(n_mfs=2))
    assert fa + fg < fa_abs + fg_abs
    with pytest.raises(ValueError, match='speed'):
        train_diagnosis(x, g, rel)
    with pytest.raises(ValueError, match='inputs'):
        DiagnosisConfig(inputs='ratio')


def test_a_relative_model_grades_only_against_a_learned_baseline():
    from bearing_health.diagnosis import DiagnosisConfig, train_diagnosis
    x, g, rpm = _speed_dependent_classes(np.random.default_rng(4))
    model = HealthModel(train_diagnosis(x, g, DiagnosisConfig(n_mfs=2, inputs='relative'), speed_rpm=rpm))
    assert model.relative and not HealthModel(train_diagnosis(x, g)).relative
    healthy = x[(g == 1) & (rpm == 1800.0)].mean(axis=0)
    base = dict(zip(('nie', 'cd', 'macw'), healthy))
    large = 2.2 * healthy                                  # grade 3 at any speed
    assert model.grade(*large) is None                      # no baseline learned yet
    assert model.grade(*large, baseline={**base, 'cd': float('nan')}) is None
    assert grade_to_level(model.grade(*large, baseline=base)) == 3
    assert grade_to_level(model.grade(*healthy, baseline=base)) == 1
