// Robots: a mass matrix singular for every q (joint q1 turns a point mass on its own axis and
// has no rotor inertia) is an error at that joint: forward dynamics would divide by zero.
robot ONE {
  joint q1 : revolute {
    range = [-2, 2];  mass = 1 kg;
  }
}
