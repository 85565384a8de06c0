//! DDS Security for the swarm: who may join and which topics each node may touch.
//!
//! A keystore follows the SROS2 layout (`ros2 security create_keystore`), so that a ROS 2
//! tool can use an enclave of it through `ROS_SECURITY_KEYSTORE`:
//!
//! ```text
//! KEYSTORE/public/{identity_ca,permissions_ca}.cert.pem     the two CAs' certificates
//! KEYSTORE/private/{identity_ca,permissions_ca}.key.pem     their keys (mode 0600)
//! KEYSTORE/enclaves/governance.{xml,p7s}                    domain rules, signed
//! KEYSTORE/enclaves/hopswarm/<enclave>/                     one identity per node:
//!     cert.pem key.pem identity_ca.cert.pem permissions_ca.cert.pem
//!     governance.p7s permissions.xml permissions.p7s
//! ```
//!
//! This module writes the documents' text and finds the files; creating keys and signing is
//! `hopswarm keys` (tools), so that the nodes only read what was enrolled.

use hopswarm_proto::LanderId;
use std::fmt;
use std::ops::RangeInclusive;
use std::path::{Path, PathBuf};

/// The organisation in every subject name the keystore issues.
pub const ORGANISATION: &str = "hopswarm";

/// One enrolled identity, and so one set of permissions.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Enclave {
    World,
    Mothership,
    /// One lander process hosting the landers `ids` (one lander in the default one-each mode).
    Landers(RangeInclusive<LanderId>),
    /// Read-only access to every swarm topic (for inspection tools), writes nothing.
    Observer(String),
}

impl Enclave {
    /// The enclave of a lander process hosting `ids` (sorted, contiguous as the launcher
    /// gives them; a non-contiguous set is named by its range and so needs that range enrolled).
    pub fn for_landers(ids: &[LanderId]) -> Option<Self> {
        let (lo, hi) = (*ids.iter().min()?, *ids.iter().max()?);
        Some(Enclave::Landers(lo..=hi))
    }

    /// The enclave's name under `enclaves/hopswarm/`, also its certificate's common name.
    pub fn name(&self) -> String {
        match self {
            Enclave::World => "world".into(),
            Enclave::Mothership => "mothership".into(),
            Enclave::Landers(r) if r.start() == r.end() => format!("lander_{:03}", r.start()),
            Enclave::Landers(r) => format!("landers_{:03}-{:03}", r.start(), r.end()),
            Enclave::Observer(n) => format!("observer_{n}"),
        }
    }

    /// The X.509 subject name, in the RFC 4514 order the permissions document uses.
    pub fn subject_name(&self) -> String {
        format!("CN={},O={ORGANISATION}", self.name())
    }

    /// The `hopswarm keys enrol` arguments that make this enclave.
    pub fn enrol_args(&self) -> String {
        match self {
            Enclave::World => "--world".into(),
            Enclave::Mothership => "--mothership".into(),
            Enclave::Landers(r) if r.start() == r.end() => format!("--lander {}", r.start()),
            Enclave::Landers(r) => format!("--landers {}-{}", r.start(), r.end()),
            Enclave::Observer(n) => format!("--observer {n}"),
        }
    }

    /// DDS topic names (fnmatch patterns) this enclave may publish and subscribe, beyond the
    /// ROS 2 infrastructure every node has.
    fn topics(&self) -> (Vec<String>, Vec<String>) {
        match self {
            // The world publishes everything users see and the ticks, and reads the actions
            // (and its own /clock: ros2-client's spinner subscribes to it).
            Enclave::World => (vec!["rt/*".into()], vec!["rt/*/action".into(), "rt/clock".into()]),
            Enclave::Mothership => (vec!["rt/mothership/action".into()], vec!["rt/mothership/tick".into()]),
            Enclave::Landers(r) => (
                r.clone().map(|id| format!("rt/{}/action", hopswarm_proto::lander_namespace(id))).collect(),
                r.clone().map(|id| format!("rt/{}/tick", hopswarm_proto::lander_namespace(id))).collect(),
            ),
            Enclave::Observer(_) => (vec![], vec!["rt/*".into()]),
        }
    }
}

impl fmt::Display for Enclave {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}

/// ros2-client's own topics, which every node creates: the ROS graph, parameter events and
/// rosout (on in the world's node only; allowed so that a ROS 2 tool's default node works).
const INFRASTRUCTURE: [&str; 3] = ["ros_discovery_info", "rt/parameter_events", "rt/rosout"];

/// The domain ids a keystore's documents cover (every ROS domain id).
pub const DOMAINS: RangeInclusive<u16> = 0..=232;

/// Validity of a grant, as XSD dateTime strings (`2026-12-13T09:00:00Z`).
#[derive(Debug, Clone)]
pub struct Validity {
    pub not_before: String,
    pub not_after: String,
}

/// The signed-to-be governance document: no unauthenticated participant; discovery and
/// liveliness encrypted; every topic read- and write-access controlled, and its submessages
/// (DATA with its payload, HEARTBEAT, ACKNACK...) AES-GCM encrypted with a MAC per receiver
/// (`metadata_protection_kind` ENCRYPT_WITH_ORIGIN_AUTHENTICATION: a reader holds the
/// writer's key, but cannot forge the writer's samples to another reader).
///
/// `data_protection_kind` (a second, end-to-end encryption of the payload alone) is NONE:
/// RustDDS 0.15.1 cannot decode an encrypted payload whose length is not a multiple of 4 (it
/// looks for the crypto footer at the end of the padded payload,
/// `crypto_transform.rs::decode_serialized_payload`), so most samples would be dropped. On the
/// wire the payload is still encrypted, inside its submessage.
pub fn governance_xml() -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id_range><min>{min}</min><max>{max}</max></id_range>
      </domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT_WITH_ORIGIN_AUTHENTICATION</metadata_protection_kind>
          <data_protection_kind>NONE</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
"#,
        min = DOMAINS.start(),
        max = DOMAINS.end()
    )
}

fn topics_xml(topics: &[String]) -> String {
    topics.iter().map(|t| format!("            <topic>{t}</topic>\n")).collect()
}

/// The signed-to-be permissions document of `enclave`: exactly its own topics, on every
/// domain, within `validity`; everything else denied.
pub fn permissions_xml(enclave: &Enclave, validity: &Validity) -> String {
    let (mut publish, mut subscribe) = enclave.topics();
    let infra: Vec<String> = INFRASTRUCTURE.iter().map(|s| s.to_string()).collect();
    publish.extend(infra.iter().cloned());
    subscribe.extend(infra);
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="{name}">
      <subject_name>{subject}</subject_name>
      <validity>
        <not_before>{nb}</not_before>
        <not_after>{na}</not_after>
      </validity>
      <allow_rule>
        <domains>
          <id_range><min>{min}</min><max>{max}</max></id_range>
        </domains>
        <publish>
          <topics>
{publish}          </topics>
        </publish>
        <subscribe>
          <topics>
{subscribe}          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
"#,
        name = enclave.name(),
        subject = enclave.subject_name(),
        nb = validity.not_before,
        na = validity.not_after,
        min = DOMAINS.start(),
        max = DOMAINS.end(),
        publish = topics_xml(&publish),
        subscribe = topics_xml(&subscribe),
    )
}

/// Where a keystore keeps its parts.
#[derive(Debug, Clone)]
pub struct Keystore {
    pub root: PathBuf,
}

impl Keystore {
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Self { root: root.into() }
    }
    pub fn public_dir(&self) -> PathBuf {
        self.root.join("public")
    }
    pub fn private_dir(&self) -> PathBuf {
        self.root.join("private")
    }
    pub fn enclaves_dir(&self) -> PathBuf {
        self.root.join("enclaves")
    }
    pub fn enclave_dir(&self, enclave: &Enclave) -> PathBuf {
        self.enclaves_dir().join("hopswarm").join(enclave.name())
    }

    /// The files a node needs, under RustDDS's (and SROS2's) default names.
    pub const ENCLAVE_FILES: [&'static str; 6] =
        ["identity_ca.cert.pem", "cert.pem", "key.pem", "permissions_ca.cert.pem", "governance.p7s", "permissions.p7s"];

    /// The enclave directory of `enclave`, or a one-line error naming the missing file and the
    /// command that enrols it.
    pub fn check_enclave(&self, enclave: &Enclave) -> anyhow::Result<PathBuf> {
        let dir = self.enclave_dir(enclave);
        for f in Self::ENCLAVE_FILES {
            let p = dir.join(f);
            if !p.is_file() {
                anyhow::bail!(
                    "keystore {}: {} is not enrolled ({} is missing; run `hopswarm keys enrol {} {}`)",
                    self.root.display(),
                    enclave,
                    p.display(),
                    self.root.display(),
                    enclave.enrol_args()
                );
            }
        }
        // An enrolment out of its validity cannot start a participant (RustDDS refuses its own
        // permissions); say so here, as bad input, rather than as a DDS failure.
        let perms = dir.join("permissions.xml");
        if let Ok(xml) = std::fs::read_to_string(&perms) {
            let field = |tag: &str| {
                let open = format!("<{tag}>");
                let start = xml.find(&open)? + open.len();
                let end = start + xml[start..].find(&format!("</{tag}>"))?;
                chrono::DateTime::parse_from_rfc3339(xml[start..end].trim()).ok()
            };
            if let (Some(nb), Some(na)) = (field("not_before"), field("not_after")) {
                let now = chrono::Utc::now();
                if now < nb || now > na {
                    anyhow::bail!(
                        "keystore {}: the enrolment of {} is valid from {} to {}, not now (run `hopswarm keys enrol {} {}`)",
                        self.root.display(),
                        enclave,
                        nb.to_rfc3339(),
                        na.to_rfc3339(),
                        self.root.display(),
                        enclave.enrol_args()
                    );
                }
            }
        }
        Ok(dir)
    }
}

/// The `--keystore` of a node, if any, checked to hold `enclave`.
pub fn enclave_dir(keystore: Option<&Path>, enclave: &Enclave) -> anyhow::Result<Option<PathBuf>> {
    keystore.map(|k| Keystore::new(k).check_enclave(enclave)).transpose()
}

/// Participants DDS Security refused, as RustDDS's security log tells them: it has no API for
/// them (its `Authentication` status event does not reach ros2-client's users), so a tracing
/// layer ([`RefusalLog`]) picks its refusal messages out of the log, each distinct one once.
pub mod refusals {
    use std::collections::BTreeSet;
    use std::sync::Mutex;

    static SEEN: Mutex<BTreeSet<String>> = Mutex::new(BTreeSet::new());
    /// Distinct messages kept (one per refused participant and reason); beyond that only counted.
    const KEEP: usize = 10_000;
    static EXTRA: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

    /// RustDDS's wording for refusing a remote participant (0.15.1, `secure_discovery.rs`).
    const MARKS: [&str; 7] = [
        "incompatible Security, not matching",
        "Rejecting the remote",
        "Rejecting remote",
        "Failed to validate the identity",
        "handshake request failed",
        "handshake reply message failed",
        "final handshake message failed",
    ];

    /// Whether `message` (from a `rustdds` target) says a remote participant was refused.
    pub fn is_refusal(message: &str) -> bool {
        MARKS.iter().any(|m| message.contains(m))
    }

    /// Note a refusal; `true` if it is a new one.
    pub fn note(message: &str) -> bool {
        let mut seen = SEEN.lock().unwrap_or_else(|p| p.into_inner());
        if seen.contains(message) {
            return false;
        }
        if seen.len() >= KEEP {
            EXTRA.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        } else {
            seen.insert(message.to_string());
        }
        true
    }

    /// Distinct refusals so far.
    pub fn count() -> u64 {
        SEEN.lock().unwrap_or_else(|p| p.into_inner()).len() as u64 + EXTRA.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// The refusals so far (at most the first 10,000).
    pub fn messages() -> Vec<String> {
        SEEN.lock().unwrap_or_else(|p| p.into_inner()).iter().cloned().collect()
    }
}

/// The tracing layer that feeds [`refusals`] from RustDDS's security log (info level and up)
/// and says each new refusal once ([`crate::console::say`]: stderr and the log file).
pub struct RefusalLog;

impl<S: tracing::Subscriber> tracing_subscriber::Layer<S> for RefusalLog {
    fn on_event(&self, event: &tracing::Event<'_>, _ctx: tracing_subscriber::layer::Context<'_, S>) {
        struct Message(String);
        impl tracing::field::Visit for Message {
            fn record_debug(&mut self, field: &tracing::field::Field, value: &dyn fmt::Debug) {
                if field.name() == "message" {
                    self.0 = format!("{value:?}");
                }
            }
            fn record_str(&mut self, field: &tracing::field::Field, value: &str) {
                if field.name() == "message" {
                    self.0 = value.to_string();
                }
            }
        }
        let mut m = Message(String::new());
        event.record(&mut m);
        if refusals::is_refusal(&m.0) && refusals::note(&m.0) {
            crate::console::say(format_args!("DDS Security refused a participant: {}", m.0));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn validity() -> Validity {
        Validity { not_before: "2026-01-01T00:00:00Z".into(), not_after: "2027-01-01T00:00:00Z".into() }
    }

    #[test]
    fn a_lander_may_write_only_its_action_and_read_only_its_tick() {
        let x = permissions_xml(&Enclave::Landers(7..=7), &validity());
        assert!(x.contains("<subject_name>CN=lander_007,O=hopswarm</subject_name>"));
        let publish = &x[x.find("<publish>").unwrap()..x.find("</publish>").unwrap()];
        let subscribe = &x[x.find("<subscribe>").unwrap()..x.find("</subscribe>").unwrap()];
        assert!(publish.contains("<topic>rt/lander_007/action</topic>"));
        assert!(!publish.contains("tick") && !publish.contains("lander_008") && !publish.contains("rt/*"));
        assert!(subscribe.contains("<topic>rt/lander_007/tick</topic>"));
        assert!(!subscribe.contains("action") && !subscribe.contains("rt/*"));
        assert!(x.contains("<default>DENY</default>"));
    }

    #[test]
    fn a_lander_group_gets_each_of_its_landers_topics() {
        let e = Enclave::for_landers(&[4, 2, 3]).unwrap();
        assert_eq!(e.name(), "landers_002-004");
        let x = permissions_xml(&e, &validity());
        for id in 2..=4 {
            assert!(x.contains(&format!("<topic>rt/lander_{id:03}/action</topic>")));
            assert!(x.contains(&format!("<topic>rt/lander_{id:03}/tick</topic>")));
        }
        assert!(!x.contains("lander_001") && !x.contains("lander_005"));
    }

    #[test]
    fn the_governance_lets_no_unauthenticated_participant_in() {
        let g = governance_xml();
        assert!(g.contains("<allow_unauthenticated_participants>false</allow_unauthenticated_participants>"));
        assert!(g.contains("<discovery_protection_kind>ENCRYPT</discovery_protection_kind>"));
        assert!(g.contains("<metadata_protection_kind>ENCRYPT_WITH_ORIGIN_AUTHENTICATION</metadata_protection_kind>"));
        assert!(g.contains("<enable_write_access_control>true</enable_write_access_control>"));
        assert!(g.contains("<min>0</min><max>232</max>"));
    }

    #[test]
    fn refusals_are_told_apart_and_counted_once() {
        assert!(refusals::is_refusal(
            "Remote participant has incompatible Security, not matching with it. Remote guid: X"
        ));
        assert!(!refusals::is_refusal("Authenticated successfully Participant X"));
        let before = refusals::count();
        assert!(refusals::note("Rejecting the remote. Guid prefix: A (test)"));
        assert!(!refusals::note("Rejecting the remote. Guid prefix: A (test)"));
        assert!(refusals::note("Rejecting the remote. Guid prefix: B (test)"));
        assert_eq!(refusals::count(), before + 2);
    }

    #[test]
    fn a_missing_enclave_names_the_file_and_the_command() {
        let e = Keystore::new("/nonexistent/ks").check_enclave(&Enclave::Landers(3..=3)).unwrap_err().to_string();
        assert!(e.contains("lander_003 is not enrolled"), "{e}");
        assert!(e.contains("hopswarm keys enrol /nonexistent/ks --lander 3"), "{e}");
    }
}
