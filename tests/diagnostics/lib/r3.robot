// A second robot R3 under the same file name as inc/r3.robot (robot library shadowing).
robot R3 {
  joint a : revolute { range = [-pi, pi]; mass = 1 kg; }
}
