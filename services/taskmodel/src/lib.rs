//! skillmesh-taskmodel
