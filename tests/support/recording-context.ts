// A stand-in for a canvas 2D context that keeps the paths the painter makes, in screen pixels,
// so a Node test can check what a drawing puts where without a browser.

export interface Mark {
  /** 'fill' or 'stroke' */
  op: string;
  /** the style it was made in */
  color: string;
  width: number;
  /** the path's points: lineTo/moveTo ends and arc centres */
  points: [number, number][];
}

export interface RecordingContext {
  ctx: CanvasRenderingContext2D;
  marks: Mark[];
}

export function recordingContext(): RecordingContext {
  const marks: Mark[] = [];
  let path: [number, number][] = [];
  const state = { fillStyle: '' as unknown, strokeStyle: '' as unknown, lineWidth: 1 };
  const saved: (typeof state)[] = [];
  const target = {
    ...state,
    globalAlpha: 1,
    lineJoin: 'miter',
    lineCap: 'butt',
    save() {
      saved.push({ fillStyle: this.fillStyle, strokeStyle: this.strokeStyle, lineWidth: this.lineWidth });
    },
    restore() {
      Object.assign(this, saved.pop());
    },
    beginPath() {
      path = [];
    },
    closePath() {},
    moveTo(x: number, y: number) {
      path.push([x, y]);
    },
    lineTo(x: number, y: number) {
      path.push([x, y]);
    },
    arc(x: number, y: number) {
      path.push([x, y]);
    },
    fill() {
      marks.push({ op: 'fill', color: String(this.fillStyle), width: this.lineWidth, points: path.slice() });
    },
    stroke() {
      marks.push({ op: 'stroke', color: String(this.strokeStyle), width: this.lineWidth, points: path.slice() });
    },
    createRadialGradient() {
      return { addColorStop() {} };
    },
  };
  return { ctx: target as Partial<CanvasRenderingContext2D> as CanvasRenderingContext2D, marks };
}
