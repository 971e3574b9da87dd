//! The explorer in a real terminal: tmux runs the binary at 80×24, keys go in with send-keys and the screen comes
//! back with capture-pane. Where tmux is not installed the tests skip with a printed reason, except in CI (`CI=true`),
//! where a missing tmux fails them: `.ci/run` installs it.

use std::path::PathBuf;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// A tmux server of this test's own (its own socket), killed when the test ends however it ends.
struct Tmux {
    socket: String,
    cwd: PathBuf,
}

impl Tmux {
    /// `name` keeps the servers of tests running at once apart.
    fn start(name: &str, width: u16, height: u16, program: &[&str]) -> Tmux {
        let socket = format!("beamsep-test-{name}-{}", std::process::id());
        let cwd = std::env::temp_dir().join(&socket);
        std::fs::create_dir_all(&cwd).unwrap();
        let tmux = Tmux { socket, cwd };
        let (w, h) = (width.to_string(), height.to_string());
        let cwd = tmux.cwd.display().to_string();
        let mut args = vec![
            "new-session",
            "-d",
            "-s",
            "explorer",
            "-x",
            &w,
            "-y",
            &h,
            "-c",
            &cwd,
        ];
        args.extend(program);
        tmux.run(&args);
        tmux.run(&["set-option", "-t", "explorer", "remain-on-exit", "on"]);
        tmux
    }

    fn run(&self, args: &[&str]) -> Output {
        let output = Command::new("tmux")
            .arg("-L")
            .arg(&self.socket)
            .args(args)
            .output()
            .unwrap();
        assert!(
            output.status.success(),
            "tmux {args:?}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        output
    }

    fn keys(&self, keys: &[&str]) {
        let mut args = vec!["send-keys", "-t", "explorer"];
        args.extend(keys);
        self.run(&args);
    }

    fn screen(&self) -> String {
        String::from_utf8_lossy(&self.run(&["capture-pane", "-p", "-t", "explorer"]).stdout)
            .into_owned()
    }

    /// Waits (at most a minute) for the screen to satisfy `done`, and returns it.
    fn wait_for(&self, what: &str, done: impl Fn(&str) -> bool) -> String {
        let deadline = Instant::now() + Duration::from_secs(60);
        loop {
            let screen = self.screen();
            if done(&screen) {
                return screen;
            }
            assert!(
                Instant::now() < deadline,
                "timed out waiting for {what}; the screen:\n{screen}"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = Command::new("tmux")
            .arg("-L")
            .arg(&self.socket)
            .arg("kill-server")
            .output();
        let _ = std::fs::remove_dir_all(&self.cwd);
    }
}

/// Whether the environment says it is CI (`CI=true`, as GitHub, GitLab and most others set it, or `CI=1`).
fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v.eq_ignore_ascii_case("true") || v == "1")
}

/// Whether to skip for want of tmux: only outside CI, saying so; in CI a missing tmux fails the test.
fn tmux_missing() -> bool {
    if Command::new("tmux").arg("-V").output().is_ok() {
        return false;
    }
    assert!(
        !in_ci(),
        "tmux is not installed, and CI is set: the explorer must be driven in a real terminal in CI \
         (.ci/run installs tmux with apt-get)"
    );
    eprintln!(
        "skipped: tmux is not installed, so the explorer cannot be driven in a real terminal"
    );
    true
}

/// The skip above, checked: this test binary run again with no tmux on its PATH passes with the skip message
/// outside CI and fails with the reason in CI.
#[test]
fn without_tmux_the_tests_skip_locally_and_fail_in_ci() {
    let run = |ci: Option<&str>| {
        let mut command = Command::new(std::env::current_exe().unwrap());
        command
            .args([
                "--exact",
                "the_explorer_in_a_real_terminal_at_80x24",
                "--nocapture",
                "--test-threads=1",
            ])
            .env("PATH", "/nonexistent-beamsep-test");
        match ci {
            Some(value) => command.env("CI", value),
            None => command.env_remove("CI"),
        };
        let output = command.output().unwrap();
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        );
        (output.status.success(), text)
    };
    let (passed, text) = run(None);
    assert!(
        passed && text.contains("skipped: tmux is not installed"),
        "{text}"
    );
    let (passed, text) = run(Some("true"));
    assert!(
        !passed && text.contains("tmux is not installed, and CI is set"),
        "{text}"
    );
}

impl Tmux {
    /// The text of a file the session's shell writes, once it is complete (ends with a newline).
    fn file(&self, name: &str) -> String {
        let path = self.cwd.join(name);
        let deadline = Instant::now() + Duration::from_secs(30);
        loop {
            if let Ok(text) = std::fs::read_to_string(&path)
                && text.ends_with('\n')
            {
                return text;
            }
            assert!(
                Instant::now() < deadline,
                "{name} was not written; the screen:\n{}",
                self.screen()
            );
            std::thread::sleep(Duration::from_millis(100));
        }
    }
}

/// A panic on the UI thread (injected with BEAMSEP_FAULT) ends the explorer with its message, and the terminal is
/// back as it was: line discipline on (echo, canonical input), alternate screen left.
#[test]
fn the_terminal_is_restored_after_a_panic_in_the_ui_thread() {
    if tmux_missing() {
        return;
    }
    let binary = env!("CARGO_BIN_EXE_beamsep");
    let script = r#"env BEAMSEP_FAULT=ui-panic LC_ALL=C "$0" 2> panic.txt; echo "exit $?" > exit-status; stty -a > stty.txt"#;
    let tmux = Tmux::start("ui-panic", 80, 24, &["sh", "-c", script, binary]);
    let exit = tmux.file("exit-status");
    assert_ne!(exit.trim(), "exit 0", "a panic is a failure");
    let stty = tmux.file("stty.txt");
    let flags: Vec<&str> = stty.split_whitespace().collect();
    for flag in ["echo", "icanon", "icrnl"] {
        assert!(flags.contains(&flag), "{flag} is restored: {stty}");
    }
    let message = std::fs::read_to_string(tmux.cwd.join("panic.txt")).unwrap();
    assert!(
        message.contains("injected by BEAMSEP_FAULT=ui-panic"),
        "{message}"
    );
    let screen = tmux.screen();
    assert!(
        !screen.contains("deflection"),
        "the alternate screen is left:\n{screen}"
    );
}

/// A panic in a solver worker is shown in the explorer, which goes on and quits cleanly.
#[test]
fn a_worker_panic_is_shown_and_the_explorer_goes_on() {
    if tmux_missing() {
        return;
    }
    let binary = env!("CARGO_BIN_EXE_beamsep");
    let script = r#"env BEAMSEP_FAULT=worker-panic LC_ALL=C "$0"; echo "exit $?" > exit-status"#;
    let tmux = Tmux::start("worker-panic", 80, 24, &["sh", "-c", script, binary]);
    tmux.wait_for("the worker's error", |s| {
        s.contains("thread panicked: injected")
    });
    tmux.keys(&["1"]);
    tmux.wait_for("the explorer still answering", |s| {
        s.contains("[1 deflection]")
    });
    tmux.keys(&["q"]);
    assert_eq!(tmux.file("exit-status").trim(), "exit 0");
}

#[test]
fn the_explorer_in_a_real_terminal_at_80x24() {
    if tmux_missing() {
        return;
    }
    let binary = env!("CARGO_BIN_EXE_beamsep");
    // A locale that is not UTF-8: the explorer falls back to ASCII glyphs, which any terminal shows. The shell
    // around it writes its exit status to a file in the session's folder.
    let script = r#"env LC_ALL=C LANG=C NO_COLOR=1 "$0"; echo "exit $?" > exit-status"#;
    let tmux = Tmux::start("drive", 80, 24, &["sh", "-c", script, binary]);

    let screen = tmux.wait_for("the first runs", |s| {
        s.contains("[2 trajectory]") && s.contains("steps")
    });
    assert!(screen.is_ascii(), "{screen}");
    assert!(screen.contains("Unsprung mass u and beam w"), "{screen}");
    assert!(screen.lines().all(|line| line.chars().count() <= 80));
    assert_eq!(screen.lines().count(), 24, "{screen}");

    tmux.keys(&["1"]);
    tmux.wait_for("the deflection view", |s| s.contains("[1 deflection]"));

    // Beam length 4.5 m -> 5 m: down one field, edit, clear, type, commit; the run follows.
    tmux.keys(&["j", "Enter", "BSpace", "BSpace", "BSpace", "5", "Enter"]);
    tmux.wait_for("the new length", |s| {
        s.lines()
            .any(|l| l.contains("length L") && l.contains(" 5 m"))
    });
    tmux.wait_for("the run of the new length", |s| !s.contains("running"));

    // A refused value keeps the old one and says why.
    tmux.keys(&["Enter", "BSpace", "-", "2", "Enter"]);
    tmux.wait_for("the reason", |s| s.contains("! must be from 1e-3"));
    tmux.keys(&["Escape"]);
    tmux.wait_for("the edit dropped", |s| {
        !s.contains("! must be") && s.contains(" 5 m")
    });

    tmux.run(&["resize-window", "-t", "explorer", "-x", "50", "-y", "14"]);
    tmux.wait_for("the too-small notice", |s| s.contains("too small"));
    tmux.run(&["resize-window", "-t", "explorer", "-x", "80", "-y", "24"]);
    tmux.wait_for("the explorer again", |s| s.contains("[1 deflection]"));

    tmux.keys(&["?"]);
    tmux.wait_for("the help", |s| {
        s.contains("Keys") && s.contains("previous / next field")
    });
    tmux.keys(&["Escape"]);
    tmux.wait_for("the help closed", |s| !s.contains("previous / next field"));

    // Esc on the main screen does not quit; q with the unsaved length asks, and n stays.
    tmux.keys(&["Escape"]);
    std::thread::sleep(Duration::from_millis(300));
    assert!(
        tmux.screen().contains("[1 deflection]"),
        "Esc quit the explorer"
    );
    tmux.keys(&["q"]);
    tmux.wait_for("the quit question", |s| {
        s.contains("unsaved changes") && s.contains("quit anyway? y/n")
    });
    tmux.keys(&["n"]);
    tmux.wait_for("the question gone", |s| !s.contains("quit anyway"));

    // Tab gives the chart the focus; the arrows move its cursor, which reads off the curves.
    tmux.keys(&["Tab", "Right", "Right"]);
    tmux.wait_for("the cursor read-off", |s| s.contains("cursor x/L 0.52:"));
    // On the map, ↑ moves the cursor up the swept values; it reads off the value, the x/L and the layers in flight
    // (the sweep need not have finished: its values are known when it starts). x stops the sweep.
    tmux.keys(&["4", "Up"]);
    tmux.wait_for("the map cursor read-off", |s| {
        s.contains("cursor speed 105 km/h, x/L 0.52:")
    });
    tmux.keys(&["x", "1", "Tab"]);
    tmux.wait_for("the focus back on the form", |s| !s.contains("cursor x/L"));

    // e writes the run, the frame and the chart into the current directory, and says so.
    tmux.keys(&["e"]);
    tmux.wait_for("the export", |s| {
        s.contains("exported ./default-deflection.csv")
    });
    for suffix in [".csv", ".json", ".txt", ".svg"] {
        let path = tmux.cwd.join(format!("default-deflection{suffix}"));
        assert!(path.is_file(), "{} is written", path.display());
    }
    let frame = std::fs::read_to_string(tmux.cwd.join("default-deflection.txt")).unwrap();
    assert!(frame.contains("[1 deflection]"), "{frame}");

    // A save goes into the current directory (the session's folder), under the preset's name.
    tmux.keys(&["w"]);
    tmux.wait_for("the save prompt", |s| {
        s.contains("Save preset") && s.contains("to ./default.toml")
    });
    tmux.keys(&["Enter"]);
    tmux.wait_for("the save", |s| s.contains("saved ./default.toml"));
    let saved = std::fs::read_to_string(tmux.cwd.join("default.toml")).unwrap();
    assert!(
        saved.lines().any(|l| l == "length = 5.0"),
        "the edited length is saved:\n{saved}"
    );

    // From the chart, 4 opens the map (on the form's length field it would start typing a length).
    tmux.keys(&["Tab", "4"]);
    tmux.wait_for("the map's sweep", |s| {
        s.contains("Separation map") && s.contains("runs")
    });
    tmux.keys(&["x"]);

    tmux.keys(&["q"]);
    let exit_file = tmux.cwd.join("exit-status");
    let deadline = Instant::now() + Duration::from_secs(20);
    let exit = loop {
        if let Ok(text) = std::fs::read_to_string(&exit_file)
            && text.ends_with('\n')
        {
            break text;
        }
        assert!(
            Instant::now() < deadline,
            "the explorer did not quit:\n{}",
            tmux.screen()
        );
        std::thread::sleep(Duration::from_millis(100));
    };
    assert_eq!(exit.trim(), "exit 0", "the explorer exits cleanly");
    let after = tmux.screen();
    assert!(
        !after.contains("deflection"),
        "the alternate screen is left on exit:\n{after}"
    );
}
