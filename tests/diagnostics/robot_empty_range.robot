// Robot: a joint range whose lower bound is not below the upper one; a joint without a range.
robot Bad {
  joint q1 : revolute { range = [pi/2, -pi/2]; }
  joint q2 : prismatic { range = [100, 100] mm; }
  joint q3 : revolute { mass = 1 kg; }
}
