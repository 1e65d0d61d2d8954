//! The FMI 3.0 C types, by hand (fmi3PlatformTypes.h, fmi3FunctionTypes.h).
