//! The terminal workbench (`deckspec`, `deckspec tui [DIR]`): tabs of screens over the
//! project folders, rendered from immutable per-project snapshots.
//!
//! [`app`] holds the state and the pure [`app::update`] function (messages in, effects out);
//! [`snapshot`] derives every figure a screen shows from a run result, once; [`view`] and
//! [`screens`] draw; [`keymap`] maps keys to [`action::Action`]s from a TOML file;
//! [`theme`] picks colours (NO_COLOR, 16 colours, monochrome) and markers.

pub mod action;
pub mod app;
pub mod effects;
pub mod format;
pub mod keymap;
pub mod runtime;
pub mod screens;
pub mod snapshot;
pub mod theme;
pub mod view;
pub mod widgets;
