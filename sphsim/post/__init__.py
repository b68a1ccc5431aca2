"""Post-processing: read a result file and compare it with theory or experiment."""
