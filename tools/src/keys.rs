//! `hopswarm keys`: a DDS Security keystore for the swarm (layout and documents in
//! `hopswarm_ros::security`), made with OpenSSL.
//!
//! - `init DIR [--landers N]` creates the identity CA and the permissions CA (ECDSA P-256),
//!   signs the governance document, and enrols the world, the mothership and landers 0..N;
//! - `enrol DIR --world | --mothership | --lander K | --landers A-B | --observer NAME` issues
//!   one more identity: a certificate from the identity CA and a permissions document, signed
//!   by the permissions CA, that allows exactly that node's topics.
//!
//! The CAs' keys stay in `DIR/private` and each node's key in its enclave, all mode 0600;
//! nothing here prints a key.

use crate::cli::KeysCmd;
use crate::common::out;
use crate::fail::{Failure, OrInput as _};
use anyhow::{bail, Context as _};
use chrono::{DateTime, Duration, SecondsFormat, Utc};
use hopswarm_proto::LanderId;
use hopswarm_ros::security::{governance_xml, permissions_xml, Enclave, Keystore, Validity, ORGANISATION};
use openssl::asn1::Asn1Time;
use openssl::bn::{BigNum, MsbOption};
use openssl::ec::{EcGroup, EcKey};
use openssl::hash::MessageDigest;
use openssl::nid::Nid;
use openssl::pkcs7::{Pkcs7, Pkcs7Flags};
use openssl::pkey::{PKey, Private};
use openssl::stack::Stack;
use openssl::x509::extension::{BasicConstraints, KeyUsage};
use openssl::x509::{X509Name, X509NameBuilder, X509};
use std::io::Write as _;
use std::os::unix::fs::{OpenOptionsExt as _, PermissionsExt as _};
use std::path::Path;

const IDENTITY_CA: &str = "identity_ca";
const PERMISSIONS_CA: &str = "permissions_ca";

/// How long an enrolment is valid: from `start` for `days`.
#[derive(Debug, Clone, Copy)]
pub struct Period {
    pub start: DateTime<Utc>,
    pub days: u32,
}

impl Period {
    fn end(&self) -> DateTime<Utc> {
        self.start + Duration::days(i64::from(self.days))
    }
    fn validity(&self) -> Validity {
        Validity {
            not_before: self.start.to_rfc3339_opts(SecondsFormat::Secs, true),
            not_after: self.end().to_rfc3339_opts(SecondsFormat::Secs, true),
        }
    }
}

fn ec_key() -> anyhow::Result<PKey<Private>> {
    let group = EcGroup::from_curve_name(Nid::X9_62_PRIME256V1)?;
    Ok(PKey::from_ec_key(EcKey::generate(&group)?)?)
}

fn subject(common_name: &str) -> anyhow::Result<X509Name> {
    let mut b = X509NameBuilder::new()?;
    b.append_entry_by_nid(Nid::ORGANIZATIONNAME, ORGANISATION)?;
    b.append_entry_by_nid(Nid::COMMONNAME, common_name)?;
    Ok(b.build())
}

/// A certificate for `key` named `common_name`, signed by `issuer` (self-signed if `None`).
fn certificate(
    common_name: &str,
    key: &PKey<Private>,
    issuer: Option<(&X509, &PKey<Private>)>,
    period: Period,
) -> anyhow::Result<X509> {
    let mut b = X509::builder()?;
    b.set_version(2)?;
    let mut serial = BigNum::new()?;
    serial.rand(127, MsbOption::MAYBE_ZERO, false)?;
    let serial = serial.to_asn1_integer()?;
    b.set_serial_number(&serial)?;
    let name = subject(common_name)?;
    b.set_subject_name(&name)?;
    b.set_pubkey(key)?;
    let (not_before, not_after) =
        (Asn1Time::from_unix(period.start.timestamp())?, Asn1Time::from_unix(period.end().timestamp())?);
    b.set_not_before(&not_before)?;
    b.set_not_after(&not_after)?;
    match issuer {
        None => {
            b.set_issuer_name(&name)?;
            b.append_extension(BasicConstraints::new().critical().ca().build()?)?;
            b.append_extension(KeyUsage::new().critical().key_cert_sign().crl_sign().digital_signature().build()?)?;
            b.sign(key, MessageDigest::sha256())?;
        }
        Some((ca, ca_key)) => {
            b.set_issuer_name(ca.subject_name())?;
            b.append_extension(BasicConstraints::new().critical().build()?)?;
            b.append_extension(KeyUsage::new().critical().digital_signature().key_agreement().build()?)?;
            b.sign(ca_key, MessageDigest::sha256())?;
        }
    }
    Ok(b.build())
}

/// `document` as S/MIME signed by the permissions CA (as `openssl smime -sign -text`).
fn smime_sign(document: &str, ca: &X509, ca_key: &PKey<Private>) -> anyhow::Result<Vec<u8>> {
    let flags = Pkcs7Flags::TEXT | Pkcs7Flags::DETACHED;
    let no_extra_certs: Stack<X509> = Stack::new()?;
    let p7 = Pkcs7::sign(ca, ca_key, &no_extra_certs, document.as_bytes(), flags)?;
    Ok(p7.to_smime(document.as_bytes(), flags)?)
}

fn write(path: &Path, data: &[u8], secret: bool) -> anyhow::Result<()> {
    let mut opts = std::fs::OpenOptions::new();
    opts.write(true).create(true).truncate(true).mode(if secret { 0o600 } else { 0o644 });
    let mut f = opts.open(path).with_context(|| format!("cannot write {}", path.display()))?;
    // the mode applies only to a new file: set it on a replaced one too, before writing
    f.set_permissions(std::fs::Permissions::from_mode(if secret { 0o600 } else { 0o644 }))
        .with_context(|| format!("cannot set the mode of {}", path.display()))?;
    f.write_all(data).with_context(|| format!("cannot write {}", path.display()))
}

fn read_cert(path: &Path) -> anyhow::Result<X509> {
    let pem = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    X509::from_pem(&pem).with_context(|| format!("{}: not a PEM certificate", path.display()))
}

fn read_key(path: &Path) -> anyhow::Result<PKey<Private>> {
    let pem = std::fs::read(path).with_context(|| format!("cannot read {}", path.display()))?;
    PKey::private_key_from_pem(&pem).with_context(|| format!("{}: not a PEM private key", path.display()))
}

/// Create `path` with `mode`; an existing directory keeps its mode, unless it is a private one
/// (`mode` 0700), which is made private.
fn mkdir(path: &Path, mode: u32) -> anyhow::Result<()> {
    let existed = path.is_dir();
    std::fs::create_dir_all(path).with_context(|| format!("cannot create {}", path.display()))?;
    if !existed || mode == 0o700 {
        std::fs::set_permissions(path, std::fs::Permissions::from_mode(mode))
            .with_context(|| format!("cannot set the mode of {}", path.display()))?;
    }
    Ok(())
}

/// Create the keystore `dir` (refusing one that already has CAs) and enrol `enclaves`.
pub fn init(dir: &Path, period: Period, enclaves: &[Enclave]) -> anyhow::Result<()> {
    let ks = Keystore::new(dir);
    for ca in [IDENTITY_CA, PERMISSIONS_CA] {
        let p = ks.private_dir().join(format!("{ca}.key.pem"));
        if p.exists() {
            bail!(
                "{}: already a keystore ({} exists); enrol more nodes with `hopswarm keys enrol`",
                dir.display(),
                p.display()
            );
        }
    }
    mkdir(dir, 0o755)?;
    mkdir(&ks.public_dir(), 0o755)?;
    mkdir(&ks.private_dir(), 0o700)?;
    mkdir(&ks.enclaves_dir(), 0o755)?;
    // The CAs outlive the enrolments they sign by default (ten years at least).
    let ca_period = Period { start: period.start, days: period.days.max(3650) };
    for ca in [IDENTITY_CA, PERMISSIONS_CA] {
        let key = ec_key()?;
        let cert = certificate(&format!("hopswarm {}", ca.replace('_', " ")), &key, None, ca_period)?;
        write(&ks.private_dir().join(format!("{ca}.key.pem")), &key.private_key_to_pem_pkcs8()?, true)?;
        write(&ks.public_dir().join(format!("{ca}.cert.pem")), &cert.to_pem()?, false)?;
    }
    let (pca, pca_key) = ca(&ks, PERMISSIONS_CA)?;
    let gov = governance_xml();
    write(&ks.enclaves_dir().join("governance.xml"), gov.as_bytes(), false)?;
    write(&ks.enclaves_dir().join("governance.p7s"), &smime_sign(&gov, &pca, &pca_key)?, false)?;
    for e in enclaves {
        enrol(dir, e, period)?;
    }
    Ok(())
}

fn ca(ks: &Keystore, name: &str) -> anyhow::Result<(X509, PKey<Private>)> {
    let cert = ks.public_dir().join(format!("{name}.cert.pem"));
    if !cert.is_file() {
        bail!(
            "{}: not a keystore ({} is missing; create one with `hopswarm keys init`)",
            ks.root.display(),
            cert.display()
        );
    }
    Ok((read_cert(&cert)?, read_key(&ks.private_dir().join(format!("{name}.key.pem")))?))
}

/// Issue `enclave`'s identity and permissions in the keystore `dir` (replacing an earlier
/// enrolment of it).
pub fn enrol(dir: &Path, enclave: &Enclave, period: Period) -> anyhow::Result<()> {
    let ks = Keystore::new(dir);
    let (ica, ica_key) = ca(&ks, IDENTITY_CA)?;
    let (pca, pca_key) = ca(&ks, PERMISSIONS_CA)?;
    let out = ks.enclave_dir(enclave);
    mkdir(&out, 0o755)?;
    let key = ec_key()?;
    let cert = certificate(&enclave.name(), &key, Some((&ica, &ica_key)), period)?;
    write(&out.join("key.pem"), &key.private_key_to_pem_pkcs8()?, true)?;
    write(&out.join("cert.pem"), &cert.to_pem()?, false)?;
    write(&out.join("identity_ca.cert.pem"), &ica.to_pem()?, false)?;
    write(&out.join("permissions_ca.cert.pem"), &pca.to_pem()?, false)?;
    let gov = ks.enclaves_dir().join("governance.p7s");
    let gov = std::fs::read(&gov).with_context(|| format!("cannot read {}", gov.display()))?;
    write(&out.join("governance.p7s"), &gov, false)?;
    let perms = permissions_xml(enclave, &period.validity());
    write(&out.join("permissions.xml"), perms.as_bytes(), false)?;
    write(&out.join("permissions.p7s"), &smime_sign(&perms, &pca, &pca_key)?, false)?;
    Ok(())
}

/// `hopswarm keys init | enrol`: a bad period, node or keystore is bad input.
pub fn command(cmd: KeysCmd) -> Result<(), Failure> {
    match cmd {
        KeysCmd::Init { dir, landers, period } => {
            if landers > 999 {
                return Err(Failure::input(format!("--landers {landers} is out of range (allowed: 0..=999)")));
            }
            let enclaves = swarm_enclaves(landers);
            init(&dir, period.get()?, &enclaves).or_input()?;
            out(&format!(
                "keystore {}: CAs created, enrolled world, mothership{}\n",
                dir.display(),
                if landers > 0 { format!(" and landers 0..={}", landers - 1) } else { String::new() }
            ))
        }
        KeysCmd::Enrol { dir, who, period } => {
            let enclave = who.get()?;
            enrol(&dir, &enclave, period.get()?).or_input()?;
            out(&format!("keystore {}: enrolled {enclave}\n", dir.display()))
        }
    }
}

/// The enclaves of a whole swarm of `landers`: the world, the mothership, each lander alone
/// and, beyond 10 landers, the ranges the launcher's secure default hosts in one process
/// (ceil(N/10) landers each, see `swarm.sh --keystore`).
pub fn swarm_enclaves(landers: u16) -> Vec<Enclave> {
    let mut v = vec![Enclave::World, Enclave::Mothership];
    v.extend((0..landers).map(|id: LanderId| Enclave::Landers(id..=id)));
    let per = landers.div_ceil(10);
    if per > 1 {
        let ranges = (0..landers).step_by(per as usize).map(|a| a..=(a + per - 1).min(landers - 1));
        // a last range of one lander is that lander's own enclave
        v.extend(ranges.filter(|r| r.start() < r.end()).map(Enclave::Landers));
    }
    v
}

/// Parse `--landers A-B` (inclusive, A <= B).
pub fn parse_range(spec: &str) -> Result<std::ops::RangeInclusive<LanderId>, String> {
    let bad = || format!("--landers {spec:?}: expected a range A-B of lander ids (0..=65535, A <= B)");
    let (a, b) = spec.split_once('-').ok_or_else(bad)?;
    let a: LanderId = a.trim().parse().map_err(|_| bad())?;
    let b: LanderId = b.trim().parse().map_err(|_| bad())?;
    if a > b {
        return Err(bad());
    }
    Ok(a..=b)
}

/// Parse `--start YYYY-MM-DD` (midnight UTC, years 1970..=9899 so that the end of any
/// allowed `--days` is a valid X.509 and XSD date).
pub fn parse_start(spec: &str) -> Result<DateTime<Utc>, String> {
    use chrono::Datelike as _;
    let bad = || format!("--start {spec:?}: expected a date YYYY-MM-DD (years 1970..=9899)");
    let d = chrono::NaiveDate::parse_from_str(spec, "%Y-%m-%d").map_err(|_| bad())?;
    if !(1970..=9899).contains(&d.year()) {
        return Err(bad());
    }
    Ok(d.and_hms_opt(0, 0, 0).expect("midnight").and_utc())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_enrolled_lander_has_a_certificate_from_the_identity_ca_and_signed_permissions() {
        let dir = std::env::temp_dir().join(format!("hopswarm-keys-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let period = Period { start: Utc::now(), days: 2 };
        init(&dir, period, &[Enclave::Landers(7..=7)]).unwrap();
        let ks = Keystore::new(&dir);
        let enclave = ks.check_enclave(&Enclave::Landers(7..=7)).unwrap();
        let cert = read_cert(&enclave.join("cert.pem")).unwrap();
        let (ica, _) = ca(&ks, IDENTITY_CA).unwrap();
        assert!(cert.verify(&ica.public_key().unwrap()).unwrap());
        let cn = cert.subject_name().entries_by_nid(Nid::COMMONNAME).next().unwrap();
        assert_eq!(cn.data().to_string().unwrap(), "lander_007");
        let mode = std::fs::metadata(enclave.join("key.pem")).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o600);
        let mode = std::fs::metadata(ks.private_dir()).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o700);
        // the S/MIME permissions verify against the permissions CA and hold the document
        let smime = std::fs::read(enclave.join("permissions.p7s")).unwrap();
        let (p7, content) = Pkcs7::from_smime(&smime).unwrap();
        let (pca, _) = ca(&ks, PERMISSIONS_CA).unwrap();
        let mut store = openssl::x509::store::X509StoreBuilder::new().unwrap();
        store.add_cert(pca).unwrap();
        let mut out = Vec::new();
        p7.verify(&Stack::new().unwrap(), &store.build(), content.as_deref(), Some(&mut out), Pkcs7Flags::TEXT)
            .unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.contains("<topic>rt/lander_007/action</topic>"), "{text}");
        // a second init of the same directory is refused
        let e = init(&dir, period, &[]).unwrap_err().to_string();
        assert!(e.contains("already a keystore"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_swarm_is_enrolled_one_by_one_and_in_the_launchers_secure_ranges() {
        let names: Vec<String> = swarm_enclaves(25).iter().map(|e| e.name()).collect();
        assert_eq!(&names[..3], ["world", "mothership", "lander_000"]);
        assert!(names.contains(&"lander_024".to_string()));
        // 25 landers: 3 per process, the last process hosting 24 alone (its own enclave)
        let groups: Vec<&String> = names.iter().filter(|n| n.starts_with("landers_")).collect();
        assert_eq!(groups.len(), 8);
        assert_eq!(groups[0], "landers_000-002");
        assert_eq!(groups[7], "landers_021-023");
        assert_eq!(swarm_enclaves(10).len(), 12);
    }

    #[test]
    fn ranges_and_dates_are_checked() {
        assert_eq!(parse_range("2-5").unwrap(), 2..=5);
        assert!(parse_range("5-2").is_err());
        assert!(parse_range("x").is_err());
        assert_eq!(parse_start("2020-01-02").unwrap().timestamp(), 1_577_923_200);
        assert!(parse_start("2020-13-01").is_err());
    }
}
