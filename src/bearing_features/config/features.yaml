# Parameters of `ros2 run bearing_features features` (--ros-args --params-file features.yaml).
# Thesis defaults: 10 s windows analysed at 6 kHz, the vertical axis of an SKF 6204.
# The same values are the node's defaults without this file (a test checks).
# Serving several bearings (--bearings m1/de m1/nde), add an entry per node for its own
# values, e.g. /m1/de/features: {ros__parameters: {window_s: 5.0}}.
/**:
  ros__parameters:
    window_s: 10.0
    hop_s: 0.0            # 0 = one window after the other
    axis: "y"             # quoted: a bare y is a YAML 1.1 boolean
    bearing: SKF 6204
    speed_rpm: 1500.0     # used when no bearing/speed arrives for speed_timeout_s
    speed_timeout_s: 2.0
    analysis_rate_hz: 0.0    # 0 = the stream rate; 6000 = decimate to the thesis's 6 kHz
    compute_threads: 0    # correlation-dimension threads; 0 = every core (shared: --bearings)
    worker_nice: 10       # the analysis yields the CPU to the intake; 0 = same priority
    executor: events      # or single (SingleThreadedExecutor)
    frame_id: ""          # "" = accept the first frame id received
    reference_windows: 10     # nie_ref: windows per speed bin averaged into the reference RMS
    nie_reference_rms: 0.0    # nie_ref: a given reference RMS, m/s^2; 0 = learn it
    min_burst_samples: 1024   # bursts (PRONOSTIA: 0.1 s every 10 s) shorter than window_s
    machine_group: 2          # ISO 20816-3: 1 = 300 kW - 50 MW, 2 = 15 - 300 kW
    foundation: rigid         # ISO 20816-3: rigid or flexible
    sample_input: auto        # auto (first of bearing/accel, accel_block, imu), vector3, block, imu
    imu_reliability: reliable # or best_effort, for drivers publishing with the sensor-data QoS
