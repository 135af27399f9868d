# sim libraries: world (Embree), sensors (Kinect v1), robot (Bullet), simulator.
# Each helper module adds its add_subdirectory line here once its folder builds.
