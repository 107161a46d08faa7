//! Runs `fmu-cycles` (src/bin) under valgrind; see tests/leak_check.rs.
