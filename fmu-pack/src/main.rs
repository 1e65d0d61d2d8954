//! `fmu-pack`: builds and packs `target/fmu/HydraulicTensioner.fmu` (FMI 2.0) and, next to
//! it, `HydraulicTensioner-fmi3.fmu` (FMI 3.0) around the same binaries.
//!
//! 1. `modelDescription.xml` (FMI 2.0), `fmi3/modelDescription.xml` and
//!    `fmi3/terminalsAndIcons.xml` are generated from the variable table and must equal the
//!    committed copies (`--xml-only` rewrites those copies instead);
//! 2. `binaries/linux64/HydraulicTensioner.so` is the FMU crate's cdylib, built here with
//!    `cargo build --release -p hydraulic-tensioner` (or taken from `--so`);
//! 3. `binaries/win64/HydraulicTensioner.dll` comes from `scripts/win64/build-dll.sh` when
//!    the cross toolchain is installed (skipped with a message otherwise; `--require-win64`
//!    makes that an error);
//! 4. `documentation/index.html` and the parameter sets `resources/params/*.json`, `*.ssv`
//!    are added, then everything is zipped byte-reproducibly (see [`archive`]);
//! 5. the FMI 3.0 archive holds the FMI 3.0 description, `terminalsAndIcons/`, the same
//!    binaries under FMI 3.0's platform tuples (`x86_64-linux`, `x86_64-windows`: FMI 3.0.2,
//!    2.5.1.4), the same parameter sets and the page in FMI 3.0's words. It is written next
//!    to the FMI 2.0 one, named `<name>-fmi3.fmu` ([`fmi3_path`]). Standard output stays the
//!    FMI 2.0 archive's path alone (scripts capture it); the FMI 3.0 path goes to standard
//!    error.

mod archive;
mod docs;

use anyhow::{bail, Context, Result};
use clap::Parser;
use hydraulic_tensioner::model_description::model_description_xml;
use hydraulic_tensioner::model_description_fmi3::model_description_fmi3_xml;
use hydraulic_tensioner::terminals_and_icons::terminals_and_icons_xml;
use hydraulic_tensioner::variables::MODEL_IDENTIFIER;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};

/// The exit code with which the win64 scripts say "a needed tool is missing".
const SKIPPED: i32 = 77;

/// 1980-01-01T00:00:00Z, the zip format's epoch, as a Unix time: the timestamp of every
/// entry and of the win64 DLL's PE header.
const ZIP_EPOCH: u64 = 315_532_800;

/// What to install for the win64 DLL (docs/build.md, scripts/win64/README.md).
const WIN64_APT: &str = "apt-get install -y --no-install-recommends rustc cargo \
                         libstd-rust-dev-windows gcc-mingw-w64-x86-64";

#[derive(Parser, Debug)]
#[command(
    version,
    about = "Packs the HydraulicTensioner FMUs (FMI 2.0, and FMI 3.0 next to it)"
)]
struct Args {
    /// Only rewrite the committed model descriptions (modelDescription.xml,
    /// fmi3/modelDescription.xml, fmi3/terminalsAndIcons.xml) from the variable table, then exit.
    #[arg(long)]
    xml_only: bool,

    /// Fail when the win64 DLL cannot be built (for CI); default: skip it with a message.
    #[arg(long, conflicts_with = "no_win64")]
    require_win64: bool,

    /// Do not try to build the win64 DLL (quicker local packing).
    #[arg(long)]
    no_win64: bool,

    /// Use this linux64 library instead of building it.
    #[arg(long, value_name = "PATH")]
    so: Option<PathBuf>,

    /// Use this win64 DLL instead of building it.
    #[arg(long, value_name = "PATH", conflicts_with = "no_win64")]
    dll: Option<PathBuf>,

    /// Add a prebuilt binary for another platform, e.g. `darwin64=path/to/lib.dylib`
    /// (stored as binaries/PLATFORM/HydraulicTensioner.<its extension>). Repeatable.
    #[arg(long, value_name = "PLATFORM=PATH")]
    extra_binary: Vec<String>,

    /// Where to write the FMI 2.0 FMU [default: <repo>/target/fmu/HydraulicTensioner.fmu];
    /// the FMI 3.0 one goes next to it as NAME-fmi3.fmu.
    #[arg(short, long, value_name = "PATH")]
    output: Option<PathBuf>,
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-pack: error: {:#}", e);
            ExitCode::FAILURE
        }
    }
}

/// The repository root: this crate's parent directory.
fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-pack lives in a subdirectory of the repository")
        .to_path_buf()
}

/// Every committed generated file: its path under the repository root and its contents.
fn descriptions() -> [(&'static str, String); 3] {
    [
        ("modelDescription.xml", model_description_xml()),
        ("fmi3/modelDescription.xml", model_description_fmi3_xml()),
        ("fmi3/terminalsAndIcons.xml", terminals_and_icons_xml()),
    ]
}

/// The FMI 3.0 archive's path: `NAME-fmi3.fmu` next to the FMI 2.0 archive `NAME.fmu`.
fn fmi3_path(fmi2: &Path) -> PathBuf {
    let stem = fmi2.file_stem().unwrap_or_default().to_string_lossy();
    fmi2.with_file_name(format!("{}-fmi3.fmu", stem))
}

/// FMI 3.0's platform tuple for an FMI 2.0 platform name (FMI 3.0.2, 2.5.1.4, the table of
/// "Platform Tuple Examples"); `None` where FMI 2.0's name does not say the architecture
/// FMI 3.0 needs (`darwin64` may be either macOS architecture).
fn fmi3_platform(fmi2: &str) -> Option<&'static str> {
    match fmi2 {
        "linux64" => Some("x86_64-linux"),
        "linux32" => Some("x86-linux"),
        "win64" => Some("x86_64-windows"),
        "win32" => Some("x86-windows"),
        _ => None,
    }
}

fn run(args: Args) -> Result<()> {
    let root = repo_root();
    let generated = descriptions();
    if args.xml_only {
        for (path, text) in &generated {
            let path = root.join(path);
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir)
                    .with_context(|| format!("creating {}", dir.display()))?;
            }
            std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
            eprintln!("fmu-pack: wrote {}", path.display());
        }
        return Ok(());
    }
    let stale: Vec<&str> = generated
        .iter()
        .filter(|(path, text)| {
            std::fs::read_to_string(root.join(path)).unwrap_or_default() != *text
        })
        .map(|(path, _)| *path)
        .collect();
    if !stale.is_empty() {
        bail!(
            "{} not what src/variables.rs generates; \
             run `cargo run -p fmu-pack -- --xml-only` and commit the result",
            stale.join(", ")
        );
    }
    let [(_, xml), (_, xml3), (_, terminals)] = generated;

    let mut entries = archive::Entries::new();
    entries.insert("modelDescription.xml".into(), xml.into_bytes());

    let so = match args.so {
        Some(p) => p,
        None => build_linux_library()?,
    };
    add_binary(&mut entries, "linux64", &so)?;

    let dll = if args.no_win64 {
        eprintln!("fmu-pack: win64: skipped (--no-win64)");
        None
    } else if let Some(p) = args.dll {
        Some(p)
    } else {
        build_win64_dll(&root, args.require_win64)?
    };
    if let Some(dll) = dll {
        add_binary(&mut entries, "win64", &dll)?;
    }

    for spec in &args.extra_binary {
        let (platform, path) = spec
            .split_once('=')
            .with_context(|| format!("--extra-binary {:?}: expected PLATFORM=PATH", spec))?;
        anyhow::ensure!(
            !platform.is_empty() && platform.chars().all(|c| c.is_ascii_alphanumeric()),
            "--extra-binary {:?}: bad platform name",
            spec
        );
        add_binary(&mut entries, platform, Path::new(path))?;
    }

    let params_dir = root.join("params");
    let sets = read_param_sets(&params_dir)?;
    // Each set as JSON and as SSP parameter values (`params/NAME.ssv`, generated from the JSON
    // by `tensioner params --write`; a test of the CLI fails when one is stale or missing).
    let ssv = sorted_files(&params_dir, &["ssv"])?;
    for file in sets.iter().map(|s| &s.file).chain(&ssv) {
        entries.insert(
            format!("resources/params/{}", file),
            std::fs::read(params_dir.join(file))?,
        );
    }
    let images = read_images(&root.join("docs/img"))?;
    let advice_path = root.join("docs/coupling-advice.md");
    let advice = std::fs::read_to_string(&advice_path)
        .with_context(|| format!("reading {}", advice_path.display()))?;
    entries.insert(
        "documentation/index.html".into(),
        docs::index_html(&sets, &images, &advice, &platforms(&entries), docs::FMI2).into_bytes(),
    );

    let mut entries3 = archive::Entries::new();
    entries3.insert("modelDescription.xml".into(), xml3.into_bytes());
    entries3.insert(
        "terminalsAndIcons/terminalsAndIcons.xml".into(),
        terminals.into_bytes(),
    );
    for (name, data) in &entries {
        if let Some(rest) = name.strip_prefix("binaries/") {
            let (platform, file) = rest.split_once('/').unwrap_or((rest, ""));
            match fmi3_platform(platform) {
                Some(tuple) => {
                    entries3.insert(format!("binaries/{}/{}", tuple, file), data.clone());
                }
                None => eprintln!(
                    "fmu-pack: FMI 3.0: {} not packed: the FMI 2.0 platform {:?} names no \
                     FMI 3.0 platform tuple (architecture-system, e.g. aarch64-darwin)",
                    name, platform
                ),
            }
        } else if name.starts_with("resources/") {
            entries3.insert(name.clone(), data.clone());
        }
    }
    let page3 = docs::index_html(&sets, &images, &advice, &platforms(&entries3), docs::FMI3);
    entries3.insert("documentation/index.html".into(), page3.into_bytes());

    let out = args.output.unwrap_or_else(|| {
        root.join("target/fmu")
            .join(format!("{}.fmu", MODEL_IDENTIFIER))
    });
    let out3 = fmi3_path(&out);
    archive::write(&entries, &out)?;
    archive::write(&entries3, &out3)?;
    for (archive, list) in [(&out, &entries), (&out3, &entries3)] {
        eprintln!("fmu-pack: {}:", archive.display());
        for name in list.keys() {
            eprintln!("fmu-pack:   {}", name);
        }
        eprintln!("fmu-pack:   platforms: {}", platforms(list).join(", "));
    }
    eprintln!("fmu-pack: FMI 3.0: {}", out3.display());
    println!("{}", out.display());
    Ok(())
}

/// The platforms of the archive's binaries (`binaries/PLATFORM/...`), in order.
fn platforms(entries: &archive::Entries) -> Vec<&str> {
    let mut out: Vec<&str> = entries
        .keys()
        .filter_map(|name| name.strip_prefix("binaries/")?.split('/').next())
        .collect();
    out.dedup();
    out
}

/// Adds `path` as `binaries/PLATFORM/<modelIdentifier>.<extension of path>`.
fn add_binary(entries: &mut archive::Entries, platform: &str, path: &Path) -> Result<()> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .with_context(|| format!("{}: no file extension (.so, .dll, .dylib)", path.display()))?;
    let data = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    entries.insert(
        format!("binaries/{}/{}.{}", platform, MODEL_IDENTIFIER, ext),
        data,
    );
    Ok(())
}

/// `cargo build --release -p hydraulic-tensioner --lib`; the cdylib's path from cargo's JSON
/// messages (so CARGO_TARGET_DIR and friends are honoured without guessing).
fn build_linux_library() -> Result<PathBuf> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let output = Command::new(&cargo)
        .args([
            "build",
            "--release",
            "-p",
            "hydraulic-tensioner",
            "--lib",
            "--message-format=json-render-diagnostics",
        ])
        .current_dir(repo_root())
        .stderr(Stdio::inherit())
        .output()
        .context("running cargo build")?;
    if !output.status.success() {
        bail!("cargo build --release -p hydraulic-tensioner failed");
    }
    let stdout = String::from_utf8_lossy(&output.stdout);
    for line in stdout.lines() {
        let Ok(msg) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        let is_cdylib = msg["reason"] == "compiler-artifact"
            && msg["target"]["kind"]
                .as_array()
                .is_some_and(|k| k.iter().any(|k| k == "cdylib"));
        if !is_cdylib {
            continue;
        }
        if let Some(files) = msg["filenames"].as_array() {
            for f in files.iter().filter_map(|f| f.as_str()) {
                if f.ends_with(".so") {
                    return Ok(PathBuf::from(f));
                }
            }
        }
    }
    bail!("cargo build reported no cdylib (.so) for hydraulic-tensioner")
}

/// Runs `scripts/win64/build-dll.sh`: its last line of output is the DLL's path.
fn build_win64_dll(root: &Path, required: bool) -> Result<Option<PathBuf>> {
    let script = root.join("scripts/win64/build-dll.sh");
    let installer = root.join("scripts/win64/install-toolchain.sh");
    let hint = if installer.exists() {
        format!(
            "cross toolchain not installed: run scripts/win64/install-toolchain.sh or `{}`",
            WIN64_APT
        )
    } else {
        format!("cross toolchain not installed: run `{}`", WIN64_APT)
    };
    if !script.exists() {
        if required {
            bail!("win64: {} not found", script.display());
        }
        eprintln!("fmu-pack: win64: skipped ({} not found)", script.display());
        return Ok(None);
    }
    // binutils writes the current time into the PE header's TimeDateStamp when it links and
    // again when it strips, so two packings of the same sources would differ in those bytes
    // (and in the header checksum); with SOURCE_DATE_EPOCH set, ld and strip write that
    // instead. 1980-01-01 like the zip entries, unless the caller chose a time.
    let epoch = std::env::var("SOURCE_DATE_EPOCH").unwrap_or_else(|_| ZIP_EPOCH.to_string());
    let output = Command::new("bash")
        .arg(&script)
        .env("SOURCE_DATE_EPOCH", epoch)
        .current_dir(root)
        .stderr(Stdio::inherit())
        .output()
        .with_context(|| format!("running {}", script.display()))?;
    match output.status.code() {
        Some(0) => {
            let stdout = String::from_utf8_lossy(&output.stdout);
            let path = stdout
                .lines()
                .last()
                .context("build-dll.sh printed no path")?;
            Ok(Some(PathBuf::from(path.trim())))
        }
        Some(SKIPPED) if !required => {
            eprintln!("fmu-pack: win64: skipped ({})", hint);
            Ok(None)
        }
        Some(SKIPPED) => bail!("win64: required (--require-win64) but {}", hint),
        _ => bail!("win64: {} failed ({})", script.display(), output.status),
    }
}

/// `params/*.json`, sorted by file name; each must be valid JSON.
fn read_param_sets(dir: &Path) -> Result<Vec<docs::ParamSet>> {
    let mut sets = Vec::new();
    for file in sorted_files(dir, &["json"])? {
        let text = std::fs::read_to_string(dir.join(&file))?;
        let json = serde_json::from_str(&text)
            .with_context(|| format!("{}: not valid JSON", dir.join(&file).display()))?;
        sets.push(docs::ParamSet { file, json });
    }
    Ok(sets)
}

/// `docs/img/*.png` and `*.svg`, sorted by file name.
fn read_images(dir: &Path) -> Result<Vec<docs::Image>> {
    let mut images = Vec::new();
    for file in sorted_files(dir, &["png", "svg"])? {
        let mime = if file.ends_with(".svg") {
            "image/svg+xml"
        } else {
            "image/png"
        };
        let data = std::fs::read(dir.join(&file))?;
        images.push(docs::Image { file, mime, data });
    }
    Ok(images)
}

/// Names of the regular files in `dir` with one of `exts`, sorted (none if `dir` is missing).
fn sorted_files(dir: &Path, exts: &[&str]) -> Result<Vec<String>> {
    let Ok(read) = std::fs::read_dir(dir) else {
        return Ok(Vec::new());
    };
    let mut names = Vec::new();
    for entry in read {
        let entry = entry?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let matches = Path::new(&name)
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| exts.contains(&e));
        if matches && entry.file_type()?.is_file() {
            names.push(name);
        }
    }
    names.sort();
    Ok(names)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmi3_archive_sits_next_to_the_fmi2_one() {
        assert_eq!(
            fmi3_path(Path::new("target/fmu/HydraulicTensioner.fmu")),
            Path::new("target/fmu/HydraulicTensioner-fmi3.fmu")
        );
        assert_eq!(
            fmi3_path(Path::new("/tmp/check.fmu")),
            Path::new("/tmp/check-fmi3.fmu")
        );
    }

    #[test]
    fn platform_tuples_are_fmi3s() {
        assert_eq!(fmi3_platform("linux64"), Some("x86_64-linux"));
        assert_eq!(fmi3_platform("win64"), Some("x86_64-windows"));
        assert_eq!(fmi3_platform("darwin64"), None);
    }
}
