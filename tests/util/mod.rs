//! Helpers shared by the integration-test binaries (`mod util;` in each).
#![allow(dead_code)]

use std::path::PathBuf;

/// `../shared/data` beside the project, or `None` (after printing why) when it is absent
/// outside CI. Under `CI=true` a missing directory is a test failure, not a skip.
pub fn shared_data() -> Option<PathBuf> {
    let d = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data"));
    if d.is_dir() {
        return Some(d);
    }
    if std::env::var("CI").as_deref() == Ok("true") {
        panic!(
            "CI=true but the shared data directory {} is missing",
            d.display()
        );
    }
    println!("skipping: ../shared/data not found");
    None
}

/// A file of the committed fixtures.
pub fn fixture(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(rel)
}
