//! The `gearscope` command-line tool: a thin shell over the library.
fn main() {}
