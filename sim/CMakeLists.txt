# sim libraries: world (Embree), sensors (Kinect v1), robot (Bullet), simulator
