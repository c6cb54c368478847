//! skillmesh-dialogue (being written)
