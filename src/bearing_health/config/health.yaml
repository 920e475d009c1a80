# Parameters of `ros2 run bearing_health health` (--ros-args --params-file health.yaml).
# Relative thresholds on a baseline learned over the first 30 min (thesis section 7.4).
/**:
  ros__parameters:
    bearing_id: bearing
    hardware_id: ""
    bearing: SKF 6204
    stale_after_s: 30.0
    debounce_windows: 3
    trend_windows: 1      # windows averaged into one trend/forecast step
    threshold_mode: relative
    baseline_s: 1800.0
    model_path: ""        # "" = the installed health_model.json, "none" = rules only
