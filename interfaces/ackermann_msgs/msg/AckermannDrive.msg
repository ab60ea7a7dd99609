# Driving command for a car-like vehicle with Ackermann front-wheel steering.
# Same fields as upstream ackermann_msgs/msg/AckermannDrive (so the type hash matches).
# steering_angle is the yaw of a virtual wheel at the centre of the front axle,
# positive to the left. Speed, acceleration and jerk are taken at the vehicle's
# centre of rotation (usually the rear axle); a negative speed means reverse,
# zero acceleration / jerk means "as quickly as possible".

float32 steering_angle          # rad
float32 steering_angle_velocity # rad/s
float32 speed                   # m/s
float32 acceleration            # m/s^2
float32 jerk                    # m/s^3
