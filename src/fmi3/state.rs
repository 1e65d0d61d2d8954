//! FMI 3.0 states and the states each function may be called in.
