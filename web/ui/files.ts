// Saving and opening files in the browser: a download from bytes or text (an <a download> on a
// blob: URL, no server involved), and a file picker that hands back the chosen file's bytes.
// blob: URLs are navigations, not fetches, so the site's CSP needs nothing for them.

/** Starts the download of `data` as `filename`. */
export function download(data: Uint8Array | string, filename: string, type: string): void {
  // copy into a fresh ArrayBuffer-backed array: a Blob part must not be a view of wasm memory
  const part = typeof data === 'string' ? data : new Uint8Array(data);
  const url = URL.createObjectURL(new Blob([part], { type }));
  const a = document.createElement('a');
  a.href = url;
  a.download = filename;
  a.hidden = true;
  document.body.append(a);
  a.click();
  a.remove();
  // the download has its own reference by now; a minute is plenty for slow ones
  setTimeout(() => URL.revokeObjectURL(url), 60_000);
}

/** A filename-safe stem from a take name ("Squat & jump!" → "squat-jump"), or `fallback`. */
export function fileStem(name: string, fallback: string): string {
  const stem = name
    .normalize('NFKD')
    .toLowerCase()
    .replace(/[^a-z0-9]+/g, '-')
    .replace(/^-+|-+$/g, '')
    .slice(0, 60);
  return stem || fallback;
}

/**
 * A hidden file input; pick() opens the browser's file chooser and calls `onFile` with the
 * chosen file. The input has an id so a test can set its files directly.
 */
export class FilePicker {
  readonly input: HTMLInputElement;

  constructor(id: string, accept: string, onFile: (file: File) => void) {
    const input = document.createElement('input');
    input.type = 'file';
    input.id = id;
    input.accept = accept;
    input.hidden = true;
    input.addEventListener('change', () => {
      const file = input.files?.[0];
      // cleared so choosing the same file again fires change again
      input.value = '';
      if (file) onFile(file);
    });
    document.body.append(input);
    this.input = input;
  }

  pick(): void {
    this.input.click();
  }
}
