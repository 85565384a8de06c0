//! Writes one sample of every message type into a directory, for decoding by
//! an independent implementation (`tests/python/check_cdr.py`):
//!
//! * `<Type>.cdr`: the serialized payload (encapsulation header + CDR body),
//! * `<Type>.schema`: the type's full `ros2msg` schema text,
//! * `expected.json`: `{ "<Type>": { "ros_name": "pkg/msg/Type", "type_hash": "RIHS01_...",
//!   "value": {...} } }`.
//!
//! Usage: `cargo run -p hopswarm-msgs --example dump_samples -- DIR`

use std::collections::BTreeMap;
use std::io;
use std::path::Path;

use hopswarm_msgs::samples::{visit_samples, SampleVisitor};
use hopswarm_msgs::{encode, RosMessage};

/// Dumps every sample into `dir` (created if missing); returns how many.
pub fn dump(dir: &Path) -> io::Result<usize> {
    struct Dumper<'a> {
        dir: &'a Path,
        expected: BTreeMap<&'static str, serde_json::Value>,
        error: Option<io::Error>,
    }
    impl SampleVisitor for Dumper<'_> {
        fn visit<M: RosMessage>(&mut self, sample: &M) {
            let result = (|| -> io::Result<()> {
                if self.expected.contains_key(M::TYPE_NAME) {
                    return Err(io::Error::other(format!("two types named {}", M::TYPE_NAME)));
                }
                let base = self.dir.join(M::TYPE_NAME);
                std::fs::write(base.with_extension("cdr"), encode(sample))?;
                std::fs::write(base.with_extension("schema"), M::schema_text())?;
                let value = serde_json::to_value(sample).map_err(io::Error::other)?;
                self.expected.insert(
                    M::TYPE_NAME,
                    serde_json::json!({ "ros_name": M::ROS_NAME, "type_hash": M::type_hash(), "value": value }),
                );
                Ok(())
            })();
            if let Err(e) = result {
                self.error.get_or_insert(e);
            }
        }
    }

    std::fs::create_dir_all(dir)?;
    let mut dumper = Dumper { dir, expected: BTreeMap::new(), error: None };
    visit_samples(&mut dumper);
    if let Some(e) = dumper.error {
        return Err(e);
    }
    let json = serde_json::to_string_pretty(&dumper.expected).map_err(io::Error::other)?;
    std::fs::write(dir.join("expected.json"), json)?;
    Ok(dumper.expected.len())
}

#[allow(dead_code)] // also compiled as a module of tests/python_decode.rs
fn main() -> io::Result<()> {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "cdr_samples".to_string());
    let n = dump(Path::new(&dir))?;
    println!("wrote {n} samples to {dir}");
    Ok(())
}
