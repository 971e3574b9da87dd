//! The event loop: messages from the input thread and the workers go through `update`; the commands it answers with
//! go to the [`Worker`]; the screen is redrawn after input and progress, at most every [`FRAME_INTERVAL`].

use std::collections::VecDeque;
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;
use std::sync::mpsc::{self, Receiver, Sender};
use std::time::{Duration, Instant};

use super::app::App;
use super::message::{Command, Message};
use super::terminal::Session;
use super::update::{start, update};
use super::view;
use super::worker::{Worker, perform, solve};

/// Redraws are at least this far apart (20 a second).
pub const FRAME_INTERVAL: Duration = Duration::from_millis(50);

/// The state, the channel every message comes through, and the worker that carries out commands.
pub struct Runtime {
    pub app: App,
    worker: Worker,
    sender: Sender<Message>,
    receiver: Receiver<Message>,
}

impl Runtime {
    /// Takes the state and starts the jobs it needs.
    pub fn new(mut app: App) -> Runtime {
        let (sender, receiver) = mpsc::channel();
        let mut worker = Worker::new(sender.clone());
        for command in start(&mut app) {
            worker.execute(command);
        }
        Runtime {
            app,
            worker,
            sender,
            receiver,
        }
    }

    /// A sender for the input thread.
    pub fn sender(&self) -> Sender<Message> {
        self.sender.clone()
    }

    /// Updates the state with one message and carries out its commands; returns whether it had any.
    pub fn dispatch(&mut self, message: Message) -> bool {
        let commands = update(&mut self.app, message);
        let any = !commands.is_empty();
        for command in commands {
            self.worker.execute(command);
        }
        any
    }

    /// The next message, waiting at most `timeout`.
    pub fn next_message(&self, timeout: Duration) -> Option<Message> {
        self.receiver.recv_timeout(timeout).ok()
    }

    /// Draws and handles messages until the state says to quit or a signal came (SIGTERM, SIGHUP, SIGINT: see
    /// [`crate::interrupt::explorer`]); follows a stop and a continue (SIGTSTP, SIGCONT, Ctrl-Z) in between.
    pub fn run(&mut self, session: &mut Session) -> anyhow::Result<()> {
        let mut dirty = true;
        let mut last_draw: Option<Instant> = None;
        while !self.app.quit && !crate::interrupt::received() {
            dirty |= session.follow_job_control()?;
            let terminal = session.terminal();
            if dirty && last_draw.is_none_or(|t| t.elapsed() >= FRAME_INTERVAL) {
                let size = terminal.size()?;
                self.app.frame_size = (size.width, size.height);
                let mut screen = view::Screen::default();
                terminal.draw(|frame| screen = view::draw(frame, &self.app))?;
                self.app.screen = screen;
                last_draw = Some(Instant::now());
                dirty = false;
                if super::fault_injected(super::Fault::UiPanic) {
                    panic!("injected by BEAMSEP_FAULT=ui-panic");
                }
            }
            let Some(message) = self.next_message(FRAME_INTERVAL) else {
                continue;
            };
            let tick = matches!(message, Message::Tick);
            let started = self.dispatch(message);
            dirty |= !tick || started || self.app.playing;
            if std::mem::take(&mut self.app.suspend) {
                session.suspend()?;
            }
        }
        Ok(())
    }
}

/// Carries out commands on the calling thread until none is left: the runs, the comparison run and the sweep a state
/// needs, finished. What `render_frame` and the tests draw.
pub fn settle(app: &mut App) {
    let mut queue: VecDeque<Command> = start(app).into();
    while let Some(command) = queue.pop_front() {
        let messages = Mutex::new(Vec::new());
        match command {
            Command::Solve(job) => solve(job, &AtomicBool::new(false), &|m| {
                messages.lock().unwrap_or_else(|e| e.into_inner()).push(m)
            }),
            Command::Cancel(_) => {}
            Command::Io(task) => messages
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .push(perform(task)),
        }
        for message in messages.into_inner().unwrap_or_else(|e| e.into_inner()) {
            queue.extend(update(app, message));
        }
    }
}
