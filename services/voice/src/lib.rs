//! skillmesh-voice: offline speech in and out (thesis §5.2.2).
