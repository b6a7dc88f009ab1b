// The recording core (no DOM): model, codec, link, replayer, recorder.
export * from './model';
export { decode, encode, pack, unpack, readBody, writeBody, inputGrid, MAX_BODY_BYTES, MAX_PACKED_BYTES, type DecodeOptions } from './codec';
export { fromFragment, toFragment, fragmentBytes, recordingParam, toBase64url, fromBase64url, LINK_PARAM, MAX_LINK_CHARS } from './link';
export { Replayer, replay, trimToOut, applyStart, type SimLike, type StartableSim, type Start, type ReplayResult, type ReplayerOptions } from './replay';
export { Recorder, startRecording, type RecordableSim, type RecorderOptions, type TakeOptions } from './recorder';
export { toReplayScript, formatReplayScript, SCRIPT_SEMANTICS, type ReplayScript, type ScriptEvent } from './script';
