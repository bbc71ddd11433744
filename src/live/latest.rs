//! A one-slot channel where the newest message replaces an unread one, so
//! the sender never blocks and the receiver never falls behind. What a
//! replaced message carried that must not be lost (rows, events) is merged
//! into its successor by [`Merge`].

use crossbeam_channel::{bounded, Receiver, Sender, TryRecvError, TrySendError};

/// Folding an unread, older message into a newer one.
pub trait Merge {
    /// Takes what `older` carried that `self` must keep.
    fn absorb(&mut self, older: Self);
}

/// The sending half.
pub struct LatestSender<T> {
    tx: Sender<T>,
    rx: Receiver<T>,
}

/// The receiving half.
pub struct LatestReceiver<T> {
    rx: Receiver<T>,
}

/// The receiver is gone.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Disconnected;

/// A new latest-wins channel.
pub fn channel<T: Merge>() -> (LatestSender<T>, LatestReceiver<T>) {
    let (tx, rx) = bounded(1);
    (LatestSender { tx, rx: rx.clone() }, LatestReceiver { rx })
}

impl<T: Merge> LatestSender<T> {
    /// A second sender on the same slot.
    pub fn clone_sender(&self) -> LatestSender<T> {
        LatestSender {
            tx: self.tx.clone(),
            rx: self.rx.clone(),
        }
    }

    /// Sends `msg`, replacing (and absorbing) an unread one. Never blocks.
    pub fn send(&self, mut msg: T) -> Result<(), Disconnected> {
        loop {
            match self.tx.try_send(msg) {
                Ok(()) => return Ok(()),
                Err(TrySendError::Disconnected(_)) => return Err(Disconnected),
                Err(TrySendError::Full(m)) => {
                    msg = m;
                    // Only this sender fills the slot: once emptied here or
                    // by the receiver, the next try succeeds.
                    if let Ok(old) = self.rx.try_recv() {
                        msg.absorb(old);
                    }
                }
            }
        }
    }
}

impl<T> LatestReceiver<T> {
    /// The newest message, if one is waiting. Never blocks.
    pub fn try_recv(&self) -> Result<Option<T>, Disconnected> {
        match self.rx.try_recv() {
            Ok(m) => Ok(Some(m)),
            Err(TryRecvError::Empty) => Ok(None),
            Err(TryRecvError::Disconnected) => Err(Disconnected),
        }
    }

    /// Waits up to `timeout` for a message.
    pub fn recv_timeout(&self, timeout: std::time::Duration) -> Result<Option<T>, Disconnected> {
        match self.rx.recv_timeout(timeout) {
            Ok(m) => Ok(Some(m)),
            Err(crossbeam_channel::RecvTimeoutError::Timeout) => Ok(None),
            Err(crossbeam_channel::RecvTimeoutError::Disconnected) => Err(Disconnected),
        }
    }
}
