//! Issue 25: the shard/merge path under real engines. GNU `parallel` runs `qrrt scen --shard`
//! on one machine; a single-node Slurm (Debian's `slurm-wlm` and `munge`, started here in a
//! temporary folder on ports of its own) runs tools/cluster/scen-array.sbatch as a job array
//! and the merge as a dependent job. Both merged folders must equal the unsharded run byte for
//! byte. Each test skips with its reason when the programs are missing (.ci/run installs
//! them with apt-get).

mod common;

use common::qrrt;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The files a merged scenario run shares with the unsharded one, byte for byte.
const SAME: [&str; 6] =
    ["run.json", "summary.txt", "results.json", "results.csv", "success.svg", "oracle_calls.svg"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// `qrrt scen`'s arguments for the fixture scenarios (30 problems, rrt and qrrt).
fn scen_args() -> Vec<String> {
    let r = root();
    [
        r.join("fixtures/scen/gen-72-r55-s7.scen").display().to_string(),
        "--map-dir".into(),
        r.join("fixtures/lattices").display().to_string(),
        "--algo".into(),
        "rrt,qrrt".into(),
        "--max-nodes".into(),
        "1024".into(),
        "--qubits".into(),
        "8".into(),
        "--seed".into(),
        "5".into(),
    ]
    .into()
}

fn whole_run(dir: &Path) {
    let mut args = vec!["scen".to_string()];
    args.extend(scen_args());
    args.extend(["--out".into(), dir.join("whole").display().to_string()]);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, _, err) = qrrt(&refs);
    assert_eq!(code, 0, "{err}");
}

fn assert_same(dir: &Path, merged: &Path) {
    for f in SAME {
        let whole = std::fs::read(dir.join("whole").join(f)).unwrap();
        let got =
            std::fs::read(merged.join(f)).unwrap_or_else(|e| panic!("{}: {e}", merged.join(f).display()));
        assert!(whole == got, "{f} differs between the unsharded run and the merged shards");
    }
}

fn have(program: &str) -> bool {
    Command::new("sh")
        .args(["-c", &format!("command -v {program}")])
        .stdout(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn skip(test: &str, why: &str) {
    eprintln!("SKIP {test}: {why} (.ci/run installs it with apt-get; the install failed or was not run)");
}

#[test]
fn gnu_parallel_shards_merge_into_the_unsharded_run() {
    if !have("parallel") {
        return skip("gnu_parallel_shards_merge_into_the_unsharded_run", "GNU parallel is not installed");
    }
    let dir = common::fresh_dir("cluster", "parallel");
    whole_run(&dir);
    // The command line of docs/cli.md, with this build's binary and the fixture scenarios.
    let status = Command::new("parallel")
        .args(["--will-cite", "--halt", "now,fail=1", "-j", "2", env!("CARGO_BIN_EXE_qrrt"), "scen"])
        .args(scen_args())
        .args(["--shard", "{}/4", "--out"])
        .arg(dir.join("shard-{}"))
        .args([":::", "1", "2", "3", "4"])
        .stdout(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success(), "parallel failed: {status}");
    let merged = dir.join("merged");
    let shards: Vec<String> = (1..=4).map(|k| dir.join(format!("shard-{k}")).display().to_string()).collect();
    let mut args = vec!["merge", "--out", merged.to_str().unwrap()];
    args.extend(shards.iter().map(String::as_str));
    let (code, out, err) = qrrt(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("merged 4 scenario shards"), "{out}");
    assert_same(&dir, &merged);
}

/// munged, slurmctld and slurmd in the foreground, killed when dropped.
struct Daemons(Vec<Child>);

impl Drop for Daemons {
    fn drop(&mut self) {
        for c in &mut self.0 {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

fn spawn(program: &str, args: &[String], log: &Path) -> Child {
    let log = std::fs::File::create(log).unwrap();
    Command::new(program)
        .args(args)
        .stdout(log.try_clone().unwrap())
        .stderr(log)
        .spawn()
        .unwrap_or_else(|e| panic!("start {program}: {e}"))
}

/// A single-node cluster in `dir`: its own munge key and socket, its own ports and state.
fn start_slurm(dir: &Path) -> (Daemons, PathBuf) {
    let d = |name: &str| dir.join(name).display().to_string();
    for sub in ["state", "spool"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
    }
    let key: Vec<u8> = (0..1024u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8 ^ (std::process::id() as u8))
        .collect();
    std::fs::write(dir.join("munge.key"), key).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(dir.join("munge.key"), std::fs::Permissions::from_mode(0o400)).unwrap();
    let mut daemons = Daemons(Vec::new());
    let socket = d("munge.socket");
    daemons.0.push(spawn(
        "munged",
        &[
            "--foreground".into(),
            "--force".into(),
            format!("--socket={socket}"),
            format!("--key-file={}", d("munge.key")),
            format!("--pid-file={}", d("munged.pid")),
            format!("--log-file={}", d("munged.log")),
            format!("--seed-file={}", d("munged.seed")),
        ],
        &dir.join("munged.out"),
    ));
    wait_for(|| Path::new(&socket).exists(), "munged's socket");
    let port = 20_000 + (std::process::id() % 20_000) as u16;
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    let conf = format!(
        "ClusterName=qrrttest\nSlurmctldHost=localhost\nSlurmUser=root\nSlurmdUser=root\n\
         SlurmctldPort={port}\nSlurmdPort={}\nAuthType=auth/munge\nAuthInfo=socket={socket}\n\
         CredType=cred/munge\nStateSaveLocation={}\nSlurmdSpoolDir={}\nSlurmctldPidFile={}\n\
         SlurmdPidFile={}\nSlurmctldLogFile={}\nSlurmdLogFile={}\nProctrackType=proctrack/linuxproc\n\
         TaskPlugin=task/none\nSwitchType=switch/none\nMpiDefault=none\nSelectType=select/cons_tres\n\
         SelectTypeParameters=CR_CPU\nSchedulerType=sched/builtin\nJobCompType=jobcomp/none\n\
         JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n\
         ReturnToService=2\nNodeName=localhost CPUs={cpus} State=UNKNOWN\n\
         PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n",
        port + 1,
        d("state"),
        d("spool"),
        d("slurmctld.pid"),
        d("slurmd.pid"),
        d("slurmctld.log"),
        d("slurmd.log"),
    );
    let conf_path = dir.join("slurm.conf");
    std::fs::write(&conf_path, conf).unwrap();
    let c = conf_path.display().to_string();
    daemons.0.push(spawn(
        "slurmctld",
        &["-D".into(), "-i".into(), "-f".into(), c.clone()],
        &dir.join("slurmctld.out"),
    ));
    daemons.0.push(spawn(
        "slurmd",
        &["-D".into(), "-N".into(), "localhost".into(), "-f".into(), c],
        &dir.join("slurmd.out"),
    ));
    wait_for(
        || {
            Command::new("sinfo")
                .env("SLURM_CONF", &conf_path)
                .args(["-h", "-o", "%T"])
                .output()
                .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "idle")
        },
        "the Slurm node to come up idle",
    );
    (daemons, conf_path)
}

fn wait_for(mut ready: impl FnMut() -> bool, what: &str) {
    let start = Instant::now();
    while !ready() {
        assert!(start.elapsed() < Duration::from_secs(60), "waited 60 s for {what}");
        std::thread::sleep(Duration::from_millis(200));
    }
}

#[test]
fn a_slurm_job_array_merges_into_the_unsharded_run() {
    for p in ["munged", "slurmctld", "slurmd", "sbatch", "sinfo"] {
        if !have(p) {
            return skip("a_slurm_job_array_merges_into_the_unsharded_run", &format!("{p} is not installed"));
        }
    }
    let dir = common::fresh_dir("cluster", "slurm");
    whole_run(&dir);
    let (_daemons, conf) = start_slurm(&dir);
    let script = root().join("tools/cluster/scen-array.sbatch");
    let qrrt_bin = env!("CARGO_BIN_EXE_qrrt");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let sbatch = |args: &[String]| {
        let o = Command::new("sbatch")
            .env("SLURM_CONF", &conf)
            .env("QRRT", qrrt_bin)
            .current_dir(&out)
            .args(args)
            .output()
            .unwrap();
        assert!(o.status.success(), "sbatch {args:?}: {}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8_lossy(&o.stdout).trim().to_string()
    };
    // The array (4 shards), then the merge as a job that waits for it, as docs/cli.md shows.
    let mut args: Vec<String> = vec!["--parsable".into(), "--array=1-4".into(), script.display().to_string()];
    args.push(out.display().to_string());
    args.extend(scen_args());
    let job = sbatch(&args);
    let job = job.split(';').next().unwrap().to_string();
    let merge = format!("{qrrt_bin} merge {}/shard-* --out {}/merged", out.display(), out.display());
    // If a shard fails, the merge is cancelled instead of waiting for ever.
    sbatch(&[
        "--wait".into(),
        format!("--dependency=afterok:{job}"),
        "--kill-on-invalid-dep=yes".into(),
        "--wrap".into(),
        merge,
    ]);
    assert_same(&dir, &out.join("merged"));
}

#[test]
fn the_book_shows_the_sbatch_script_the_test_runs() {
    let book = std::fs::read_to_string(root().join("docs/cli.md")).unwrap();
    let script = std::fs::read_to_string(root().join("tools/cluster/scen-array.sbatch")).unwrap();
    assert!(book.contains(&script), "docs/cli.md must quote tools/cluster/scen-array.sbatch verbatim");
}
