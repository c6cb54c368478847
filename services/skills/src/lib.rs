//! skillmesh-skills
