rosbag2_bagfile_information:
  compression_format: ''
  compression_mode: ''
  custom_data: null
  duration:
    nanoseconds: 20563644256
  files:
  - duration:
      nanoseconds: 20563644256
    message_count: 13669
    path: aggressive.mcap
    starting_time:
      nanoseconds_since_epoch: 1797424389322938399
  message_count: 13669
  relative_file_paths:
  - aggressive.mcap
  ros_distro: jazzy
  starting_time:
    nanoseconds_since_epoch: 1797424389322938399
  storage_identifier: mcap
  topics_with_message_count:
  - message_count: 60
    topic_metadata:
      name: /diagnostics
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 4294967295
          sec: 2147483647
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 4294967295
          sec: 2147483647
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 4294967295
          sec: 2147483647
        reliability: reliable
      serialization_format: cdr
      type: diagnostic_msgs/msg/DiagnosticArray
      type_description_hash: 
        RIHS01_5a8a36efb05fb25070fa0fb3810290c0e6cd4862b54a8fb975a1ee8dc55a333e
  - message_count: 925
    topic_metadata:
      name: /tipover/command_limits
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 4294967295
          sec: 2147483647
        depth: 0
        durability: transient_local
        history: unknown
        lifespan:
          nsec: 4294967295
          sec: 2147483647
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 4294967295
          sec: 2147483647
        reliability: reliable
      serialization_format: cdr
      type: tipover_msgs/msg/CommandLimits
      type_description_hash: 
        RIHS01_2b7e8f6bc5167a3b6aeeecb64d99d437f75770a8fc37be9147dc40640acf1bd4
  - message_count: 925
    topic_metadata:
      name: /tipover/risk
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 4294967295
          sec: 2147483647
        depth: 0
        durability: transient_local
        history: unknown
        lifespan:
          nsec: 4294967295
          sec: 2147483647
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 4294967295
          sec: 2147483647
        reliability: reliable
      serialization_format: cdr
      type: tipover_msgs/msg/TipOverRisk
      type_description_hash: 
        RIHS01_96324d93d8b684b956e01870a2b7e8cb14138318b12818a8da42409e07f12fc5
  - message_count: 2033
    topic_metadata:
      name: /hydraulic_state
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 4294967295
          sec: 2147483647
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 4294967295
          sec: 2147483647
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 4294967295
          sec: 2147483647
        reliability: best_effort
      serialization_format: cdr
      type: tipover_msgs/msg/HydraulicState
      type_description_hash: 
        RIHS01_52e9aaf556632f0caad42f37cd1e9c1f881db9e05bc92637cc46512891731a0f
  - message_count: 4064
    topic_metadata:
      name: /imu
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 4294967295
          sec: 2147483647
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 4294967295
          sec: 2147483647
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 4294967295
          sec: 2147483647
        reliability: best_effort
      serialization_format: cdr
      type: sensor_msgs/msg/Imu
      type_description_hash: 
        RIHS01_7d9a00ff131080897a5ec7e26e315954b8eae3353c3f995c55faf71574000b5b
  - message_count: 2028
    topic_metadata:
      name: /joint_states
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 4294967295
          sec: 2147483647
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 4294967295
          sec: 2147483647
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 4294967295
          sec: 2147483647
        reliability: best_effort
      serialization_format: cdr
      type: sensor_msgs/msg/JointState
      type_description_hash: 
        RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e
  - message_count: 2031
    topic_metadata:
      name: /sim/ground_truth
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 4294967295
          sec: 2147483647
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 4294967295
          sec: 2147483647
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 4294967295
          sec: 2147483647
        reliability: best_effort
      serialization_format: cdr
      type: tipover_msgs/msg/GroundTruth
      type_description_hash: 
        RIHS01_e1438656bfac219318d8365cf6c96fc424277097c4cd0d2047015e382a93c38f
  - message_count: 513
    topic_metadata:
      name: /tipover/prediction
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 4294967295
          sec: 2147483647
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 4294967295
          sec: 2147483647
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 4294967295
          sec: 2147483647
        reliability: reliable
      serialization_format: cdr
      type: tipover_msgs/msg/StabilityPrediction
      type_description_hash: 
        RIHS01_b847e080b2cd9090e4855a4587475415e2c26d500434cf3e8f18bbde25725398
  - message_count: 513
    topic_metadata:
      name: /tipover/state_estimate
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 4294967295
          sec: 2147483647
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 4294967295
          sec: 2147483647
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 4294967295
          sec: 2147483647
        reliability: reliable
      serialization_format: cdr
      type: tipover_msgs/msg/StateEstimate
      type_description_hash: 
        RIHS01_0fd8d9a7c6dd6f90c7ede4bb3a865a33234c35680a4fde4df2f5da290a449da1
  - message_count: 577
    topic_metadata:
      name: /valve_cmd
      offered_qos_profiles:
      - avoid_ros_namespace_conventions: false
        deadline:
          nsec: 4294967295
          sec: 2147483647
        depth: 0
        durability: volatile
        history: unknown
        lifespan:
          nsec: 4294967295
          sec: 2147483647
        liveliness: automatic
        liveliness_lease_duration:
          nsec: 4294967295
          sec: 2147483647
        reliability: reliable
      serialization_format: cdr
      type: tipover_msgs/msg/ValveCommand
      type_description_hash: 
        RIHS01_513982341b2345f3846bb8140f40a04b422fa0ee1693a7500957a48389255d16
  version: 9
