# Time-stamped Ackermann driving command (same fields as upstream).

std_msgs/Header header
AckermannDrive drive
