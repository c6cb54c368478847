//! skillmesh-sim-robots
