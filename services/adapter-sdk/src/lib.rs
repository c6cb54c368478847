//! skillmesh-adapter
