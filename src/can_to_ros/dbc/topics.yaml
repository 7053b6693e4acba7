# Which DBC messages feed which topic of the can_to_ros node, and which message's arrival
# publishes it. Read by scripts/generate_codec.py at build time (it fails the build when a name
# here matches no message of the DBC, so a DBC change cannot silently drop a topic's inputs).
# How the signals become the fields of each message is VehicleStateAssembler
# (src/core/vehicle_state_assembler.cpp), where the units are converted.
topics:
  - name: /car/state
    key: vehicle_state
    type: can_to_ros/VehicleState
    feeds: [SPEED, WHEEL_SPEEDS, GEAR_PACKET, PCM_CRUISE, PCM_CRUISE_2]
    publish_on: [SPEED]            # ~50 Hz on the RAV4
  - name: /car/cruise
    key: cruise
    type: can_to_ros/CruiseState
    feeds: [PCM_CRUISE, PCM_CRUISE_2]
    publish_on: [PCM_CRUISE]       # ~33 Hz
  - name: /car/lead
    key: lead
    type: can_to_ros/LeadVehicle
    feeds: [DSU_CRUISE]
    publish_on: [DSU_CRUISE]
  - name: /car/radar/tracks
    key: radar_tracks
    type: can_to_ros/RadarTracks
    feeds: ["TRACK_A_*", "TRACK_B_*"]
    publish_on: [TRACK_B_15]       # the last frame of a radar cycle (as openpilot triggers)
