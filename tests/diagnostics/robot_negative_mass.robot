// Robot: masses, friction and rotor inertias are not negative.
robot Bad {
  joint q1 : revolute { range = [-pi, pi]; mass = -2 kg; viscous = -0.1 N*m*s/rad; }
  joint q2 : revolute { range = [-pi, pi]; rotor_inertia = -0.01 kg*m^2; }
}
