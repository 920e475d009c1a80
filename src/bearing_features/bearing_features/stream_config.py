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
Settings of the streaming feature computation (what the feature node's parameters make).

The node's parameter table holds the defaults; this dataclass checks a set of values,
once, for the start and for every run-time change (the node refuses a change with the
``ValueError``'s text).
"""

from dataclasses import dataclass
import math

from .characteristic import defect_frequencies
from .intake import inputs_of
from .window import WindowConfig

AXES = {'x': 0, 'y': 1, 'z': 2, 'horizontal': 0, 'vertical': 1, 'axial': 2}


def axis_index(value):
    """
    Column of an axis name.

    ``True`` is taken as 'y': ``-p axis:=y`` reaches rclpy as a YAML 1.1 boolean.
    """
    if value is True:
        return AXES['y']
    if isinstance(value, str) and value.lower() in AXES:
        return AXES[value.lower()]
    raise ValueError(f'axis must be x, y, z (or horizontal, vertical, axial); got {value!r}')


def _number(name, v):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ValueError(f'{name} must be a finite number, got {v!r}')
    return float(v)


@dataclass(frozen=True)
class StreamConfig:
    """
    Window geometry, analysed axis and speed source of one bearing's stream.

    Attributes
    ----------
    window_s, hop_s : float
        Window length and start-to-start spacing, s (``hop_s`` 0: ``window_s``).
    axis : str or bool
        Accelerometer axis analysed (see :func:`axis_index`).
    bearing : str
        Catalog name: the defect frequencies of eq. (5.4).
    speed_rpm : float
        Shaft speed used while ``bearing/speed`` is silent.
    speed_timeout_s : float
        ``bearing/speed`` older than this is ignored.
    analysis_rate_hz : float
        Integer multiples of this rate are decimated to it (0: the stream rate).
    compute_threads : int
        Correlation-dimension threads (0: every core).
    frame_id : str
        Frame id the samples must carry ('' = the first one received).
    reference_windows : int
        Windows per speed bin whose mean RMS becomes the reference of ``nie_ref``.
    nie_reference_rms : float
        Fixed reference RMS of ``nie_ref``, m/s^2 (0: learn it).
    min_burst_samples : int
        A burst shorter than the window is analysed from this many samples (0: never).
    machine_group : int
        ISO 20816-3 machine group (1 or 2).
    foundation : str
        ISO 20816-3 foundation ('rigid' or 'flexible').
    sample_input : str
        Sample input read (:data:`bearing_features.intake.INPUTS`).
    imu_reliability : str
        QoS reliability of the Imu subscription ('reliable' or 'best_effort').
    worker_nice : int
        Niceness added to the analysis thread and the threads it starts (0-19).

    """

    window_s: float
    hop_s: float
    axis: object
    bearing: str
    speed_rpm: float
    speed_timeout_s: float
    analysis_rate_hz: float
    compute_threads: int
    frame_id: str
    reference_windows: int = 10
    nie_reference_rms: float = 0.0
    min_burst_samples: int = 1024
    machine_group: int = 2
    foundation: str = 'rigid'
    sample_input: str = 'auto'
    imu_reliability: str = 'reliable'
    worker_nice: int = 10

    def __post_init__(self):
        for name in ('window_s', 'hop_s', 'speed_rpm', 'speed_timeout_s', 'analysis_rate_hz'):
            _number(name, getattr(self, name))
        if not self.hop_s >= 0:
            raise ValueError(f'hop_s must be >= 0 (0 = window_s), got {self.hop_s}')
        if not self.speed_rpm > 0:
            raise ValueError(f'speed_rpm must be > 0, got {self.speed_rpm}')
        if not self.speed_timeout_s > 0:
            raise ValueError(f'speed_timeout_s must be > 0, got {self.speed_timeout_s}')
        if not self.analysis_rate_hz >= 0:
            raise ValueError(f'analysis_rate_hz must be >= 0, got {self.analysis_rate_hz}')
        if not (isinstance(self.compute_threads, int) and self.compute_threads >= 0):
            raise ValueError(f'compute_threads must be an integer >= 0, got '
                             f'{self.compute_threads!r}')
        if not (isinstance(self.worker_nice, int) and 0 <= self.worker_nice <= 19):
            raise ValueError(f'worker_nice must be an integer from 0 to 19, got '
                             f'{self.worker_nice!r}')
        if not (isinstance(self.reference_windows, int) and self.reference_windows >= 1):
            raise ValueError(f'reference_windows must be an integer >= 1, got '
                             f'{self.reference_windows!r}')
        if not _number('nie_reference_rms', self.nie_reference_rms) >= 0:
            raise ValueError(f'nie_reference_rms must be >= 0, got {self.nie_reference_rms}')
        if self.machine_group not in (1, 2) or self.foundation not in ('rigid', 'flexible'):
            raise ValueError('machine_group must be 1 or 2 and foundation rigid or flexible, '
                             f'got {self.machine_group!r}, {self.foundation!r}')
        axis_index(self.axis)
        inputs_of(self.sample_input)
        if self.imu_reliability not in ('reliable', 'best_effort'):
            raise ValueError(f"imu_reliability must be 'reliable' or 'best_effort', got "
                             f'{self.imu_reliability!r}')
        self.window_config()                   # window_s > 0 is WindowConfig's check
        try:
            defect_frequencies(str(self.bearing), 1000.0)
        except Exception as exc:  # noqa: BLE001 - the catalog says why
            raise ValueError(f'unknown bearing {self.bearing!r}: {exc}') from None

    @property
    def axis_column(self):
        return axis_index(self.axis)

    def window_config(self):
        return WindowConfig(window_s=float(self.window_s),
                            hop_s=float(self.hop_s) if self.hop_s else None,
                            min_burst_samples=int(self.min_burst_samples))
