// The embeddable player's addresses and the <iframe> code the share box offers (core/embed.ts).
import { describe, expect, test } from 'vitest';
import { embedUrl, fullAppUrl, iframeSnippet, isEmbed } from '../web/core/embed';

const LINK = 'https://someone.github.io/glimpse/#r=AbC_-123';

describe('embed links', () => {
  test('?embed (with or without a value, among other parameters) is the embeddable player', () => {
    expect(isEmbed('?embed')).toBe(true);
    expect(isEmbed('?embed=1')).toBe(true);
    expect(isEmbed('?x=2&embed')).toBe(true);
    expect(isEmbed('')).toBe(false);
    expect(isEmbed('?embedded')).toBe(false);
  });

  test('the embed address keeps the path and the recording, and Open in Glimpse drops only embed', () => {
    const e = embedUrl(LINK);
    expect(e).toBe('https://someone.github.io/glimpse/?embed#r=AbC_-123');
    expect(fullAppUrl(e)).toBe(LINK);
    expect(embedUrl(e)).toBe(e);
    expect(fullAppUrl('http://h/glimpse/?a=1&embed#r=x')).toBe('http://h/glimpse/?a=1#r=x');
    expect(embedUrl('http://h/glimpse/?a=1#r=x')).toBe('http://h/glimpse/?a=1&embed#r=x');
  });

  test('the snippet is one <iframe> of the embed address, its attributes escaped', () => {
    const s = iframeSnippet(LINK);
    expect(s).toMatch(/^<iframe src="https:\/\/someone\.github\.io\/glimpse\/\?embed#r=AbC_-123" width="\d+" height="\d+" title="[^"]+"[^<>]*><\/iframe>$/);
    expect(s).toContain('allow="gamepad; fullscreen"');
    const odd = iframeSnippet('http://h/a"b<c>?q=1&r=2#r=x', 'say "hi" & <go>');
    expect(odd).not.toMatch(/"b<|<go>/);
    expect(odd).toContain('title="say &quot;hi&quot; &amp; &lt;go&gt;"');
  });
});
