//! What the loggers of both FMI versions hand their messages to: [`Environment`], the
//! componentEnvironment (FMI 3.0: instanceEnvironment) of one instance, which keeps the recent
//! messages and checks that the FMU passes back what it was given. The callbacks themselves are
//! each version's `logger` (FMI 2.0's variadic one is C, `fmi2/logger.c`).

use std::collections::VecDeque;
use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::{Arc, Mutex, MutexGuard};

use crate::Status;

/// Must match `FMU_HOST_MAGIC` in fmi2/logger.c.
const MAGIC: u64 = 0x464d_5568_6f73_746c;
/// Must match `FMU_HOST_BUFFER` in fmi2/logger.c: longer messages arrive cut.
pub const BUFFER: usize = 2048;
/// Messages kept per instance (for error reports); older ones are dropped.
const KEPT: usize = 64;

/// One message from the FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    /// Sequence number within the instance, from 0.
    pub seq: u64,
    /// The instanceName the FMU passed.
    pub instance_name: String,
    /// The status the FMU passed.
    pub status: Status,
    /// The category the FMU passed.
    pub category: String,
    /// The text after `vsnprintf`, cut to [`BUFFER`] - 1 bytes.
    pub text: String,
    /// The length `vsnprintf` reported for the whole text (-1 for a NULL message or a format
    /// error).
    pub length: i32,
}

impl std::fmt::Display for Message {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "[{}] {:?} {}: {}",
            self.instance_name, self.status, self.category, self.text
        )
    }
}

/// Called with every message, on the thread of the FMU call.
pub type Callback = Arc<dyn Fn(&Message) + Send + Sync>;

#[derive(Default)]
struct Records {
    count: u64,
    recent: VecDeque<Message>,
    anomalies: Vec<String>,
}

type Sink =
    unsafe extern "C" fn(*const Environment, *const c_char, c_int, *const c_char, *const c_char, c_int);

/// The componentEnvironment of one instance. Its address is handed to the FMU, so it lives in a
/// `Box` and never moves.
#[repr(C)]
pub struct Environment {
    // The first two fields are `fmu_host_environment` of logger.c.
    magic: u64,
    sink: Sink,
    instance_name: CString,
    echo: bool,
    callback: Option<Callback>,
    records: Mutex<Records>,
}

impl Environment {
    /// An environment for the instance `instance_name`. With `echo`, every message is also
    /// printed to stderr.
    pub fn new(instance_name: &str, echo: bool, callback: Option<Callback>) -> Box<Environment> {
        Box::new(Environment {
            magic: MAGIC,
            sink,
            instance_name: CString::new(instance_name.replace('\0', "")).unwrap_or_default(),
            echo,
            callback,
            records: Mutex::new(Records::default()),
        })
    }

    /// The pointer to pass as `componentEnvironment`.
    pub fn as_ptr(&self) -> *mut c_void {
        self as *const Environment as *mut c_void
    }

    fn records(&self) -> MutexGuard<'_, Records> {
        // A panic in a user callback must not make the log unreadable.
        self.records.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Messages received so far.
    pub fn count(&self) -> u64 {
        self.records().count
    }

    /// `f` of each kept message with a sequence number of at least `seq`.
    fn kept_since<T>(&self, seq: u64, f: impl Fn(&Message) -> T) -> Vec<T> {
        self.records()
            .recent
            .iter()
            .filter(|m| m.seq >= seq)
            .map(f)
            .collect()
    }

    /// The kept messages with a sequence number of at least `seq`.
    pub fn messages_since(&self, seq: u64) -> Vec<Message> {
        self.kept_since(seq, Message::clone)
    }

    /// The texts of the kept messages with a sequence number of at least `seq`.
    pub fn texts_since(&self, seq: u64) -> Vec<String> {
        self.kept_since(seq, |m| m.text.clone())
    }

    /// Problems with the calls themselves: an instanceName other than the instance's, a message
    /// that is not UTF-8 or that `vsnprintf` could not format.
    pub fn anomalies(&self) -> Vec<String> {
        self.records().anomalies.clone()
    }

    /// The environment at `p`, which the FMU passes back to a callback. An FMU that passes
    /// anything but the environment it was given would make a real master dereference garbage:
    /// the process stops loudly instead of guessing, as logger.c does for FMI 2.0.
    ///
    /// # Safety
    /// `p` is NULL or points to at least the 8 bytes of a magic number.
    pub(crate) unsafe fn from_ptr<'a>(p: *mut c_void) -> &'a Environment {
        // SAFETY: per the contract, the first 8 bytes are readable; the magic number says the
        // rest is an Environment.
        if p.is_null() || unsafe { *(p as *const u64) } != MAGIC {
            eprintln!(
                "fmu-host: the FMU called back with an instanceEnvironment ({p:?}) that is not \
                 the one given to it"
            );
            std::process::abort();
        }
        // SAFETY: checked above.
        unsafe { &*(p as *const Environment) }
    }

    /// The instance's name as C text.
    pub(crate) fn instance_name(&self) -> &CStr {
        &self.instance_name
    }

    /// Records one message (the FMU's strings as it passed them, `text` already formatted,
    /// `length` its full length or -1).
    pub(crate) fn receive(
        &self,
        instance_name: *const c_char,
        status: c_int,
        category: *const c_char,
        text: *const c_char,
        length: c_int,
    ) {
        // SAFETY: logger.c passes the FMU's NUL-terminated strings (or NULL) and its own buffer.
        let read = |p: *const c_char| (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) });
        let name = read(instance_name);
        let mut anomalies = Vec::new();
        if name != Some(self.instance_name.as_c_str()) {
            anomalies.push(format!(
                "instanceName {:?} instead of {:?}",
                name,
                self.instance_name.as_c_str()
            ));
        }
        let text_c = read(text).unwrap_or_default();
        if std::str::from_utf8(text_c.to_bytes()).is_err() {
            anomalies.push(format!("message is not UTF-8: {text_c:?}"));
        }
        if length < 0 {
            anomalies.push("message is NULL or vsnprintf failed".into());
        }
        let lossy = |c: Option<&CStr>| c.map(|c| c.to_string_lossy().into_owned()).unwrap_or_default();
        let mut message = Message {
            seq: 0,
            instance_name: lossy(name),
            status: Status::from_raw(status),
            category: lossy(read(category)),
            text: text_c.to_string_lossy().into_owned(),
            length,
        };
        {
            let mut r = self.records();
            message.seq = r.count;
            r.count += 1;
            if r.recent.len() == KEPT {
                r.recent.pop_front();
            }
            r.recent.push_back(message.clone());
            for a in anomalies {
                r.anomalies.push(format!("message {}: {a}", message.seq));
            }
        }
        if self.echo {
            eprintln!("{message}");
        }
        if let Some(callback) = &self.callback {
            callback(&message);
        }
    }
}

/// Where logger.c delivers each formatted message.
unsafe extern "C" fn sink(
    env: *const Environment,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    text: *const c_char,
    length: c_int,
) {
    // A panic must not unwind into C (and from there into the FMU).
    let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        // SAFETY: fmi2/logger.c checked the magic number, so `env` is an `Environment`.
        let env = unsafe { &*env };
        env.receive(instance_name, status, category, text, length);
    }));
}

#[cfg(test)]
mod tests {
    use super::*;
    // The messages come through FMI 2.0's C logger, the one that formats.
    use crate::fmi2::logger::c_logger;

    fn log(env: &Environment, format: &CStr, argument: &CStr) {
        // SAFETY: valid strings, a "%s"-style format with one string argument.
        unsafe {
            c_logger()(
                env.as_ptr(),
                c"me".as_ptr(),
                3,
                c"logStatusError".as_ptr(),
                format.as_ptr(),
                argument.as_ptr(),
            );
        }
    }

    #[test]
    fn messages_are_formatted_by_vsnprintf() {
        let env = Environment::new("me", false, None);
        log(&env, c"%s", c"100% sure");
        log(&env, c"<%s>", c"x");
        let m = env.messages_since(0);
        assert_eq!(m.len(), 2);
        assert_eq!(m[0].text, "100% sure");
        assert_eq!(m[0].status, Status::Error);
        assert_eq!(m[0].category, "logStatusError");
        assert_eq!(m[1].text, "<x>");
        assert_eq!(m[1].seq, 1);
        assert!(env.anomalies().is_empty());
    }

    #[test]
    fn long_messages_are_cut_and_their_length_reported() {
        let env = Environment::new("me", false, None);
        let long = CString::new("x".repeat(5000)).unwrap();
        log(&env, c"%s", &long);
        let m = &env.messages_since(0)[0];
        assert_eq!(m.text.len(), BUFFER - 1);
        assert_eq!(m.length, 5000);
    }

    #[test]
    fn a_wrong_instance_name_is_an_anomaly() {
        let env = Environment::new("other", false, None);
        log(&env, c"%s", c"hello");
        assert_eq!(env.anomalies().len(), 1);
    }

    #[test]
    fn the_callback_sees_every_message() {
        let seen = Arc::new(Mutex::new(Vec::new()));
        let s = seen.clone();
        let env = Environment::new(
            "me",
            false,
            Some(Arc::new(move |m: &Message| {
                s.lock().unwrap().push(m.text.clone())
            })),
        );
        for _ in 0..100 {
            log(&env, c"%s", c"m");
        }
        assert_eq!(seen.lock().unwrap().len(), 100);
        assert_eq!(env.count(), 100);
        assert_eq!(env.messages_since(0).len(), KEPT);
    }
}
