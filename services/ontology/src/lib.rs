//! skillmesh-ontology
