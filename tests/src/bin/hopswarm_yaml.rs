//! Prints the first messages of every topic of a recording as `hopswarm topic echo` prints
//! them (`hopswarm_msgs::yaml`, default truncation), as JSON lines `{"topic", "index", "yaml"}`,
//! for `tests/python/check_echo_yaml.py` to compare with PyYAML. Not part of the product.
//!
//! usage: hopswarm_yaml RUN.mcap [PER_TOPIC]
//!        hopswarm_yaml --scalars < JSON  (a JSON array of strings and `{"f64_bits": "N"}` floats in, the YAML
//!        document of each as a JSON array of strings out: for the differential check of
//!        `check_echo_yaml.py scalars`)

use hopswarm_msgs::yaml::{message_value, EchoOptions, Value};
use hopswarm_msgs::{RosMessage, TypeVisitor};
use std::collections::BTreeMap;

struct Render<'a> {
    ros_type: &'a str,
    cdr: &'a [u8],
    out: Option<anyhow::Result<String>>,
}

impl TypeVisitor for Render<'_> {
    fn visit<M: RosMessage>(&mut self) {
        if self.out.is_none() && M::ROS_NAME == self.ros_type {
            self.out = Some((|| {
                let m: M = hopswarm_msgs::decode(self.cdr)?;
                Ok(message_value(&m)?.truncated(&EchoOptions::default()).to_yaml())
            })());
        }
    }
}

fn scalars() -> anyhow::Result<()> {
    let input: Vec<serde_json::Value> = serde_json::from_reader(std::io::stdin())?;
    let out: Vec<String> = input
        .iter()
        .map(|v| match v {
            serde_json::Value::String(s) => Ok(Value::Str(s.clone()).to_yaml()),
            // a float as its bits, exactly (a JSON number may not parse back to the same f64)
            serde_json::Value::Object(o) => {
                let bits = o.get("f64_bits").and_then(|b| b.as_str()).and_then(|b| b.parse::<u64>().ok());
                let bits = bits.ok_or_else(|| anyhow::anyhow!("expected {{\"f64_bits\": \"N\"}}"))?;
                Ok(Value::Float(f64::from_bits(bits)).to_yaml())
            }
            other => Err(anyhow::anyhow!("not a scalar: {other}")),
        })
        .collect::<anyhow::Result<_>>()?;
    println!("{}", serde_json::to_string(&out)?);
    Ok(())
}

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let path = args.next().ok_or_else(|| anyhow::anyhow!("usage: hopswarm_yaml RUN.mcap [PER_TOPIC]"))?;
    if path == "--scalars" {
        return scalars();
    }
    let per_topic: usize = args.next().map_or(Ok(3), |n| n.parse())?;
    let bytes = std::fs::read(&path)?;
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes)? {
        let m = m?;
        let index = seen.entry(m.channel.topic.clone()).or_insert(0);
        if *index < per_topic {
            let ros_type = m.channel.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default();
            let mut r = Render { ros_type: &ros_type, cdr: &m.data, out: None };
            hopswarm_msgs::visit_types(&mut r);
            let yaml = r.out.ok_or_else(|| anyhow::anyhow!("{}: unknown type {ros_type}", m.channel.topic))??;
            println!("{}", serde_json::json!({"topic": m.channel.topic, "index": *index, "yaml": yaml}));
        }
        *index += 1;
    }
    Ok(())
}
