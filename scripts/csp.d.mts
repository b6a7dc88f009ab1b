/** The production Content-Security-Policy header value (see csp.mjs). */
export declare const CSP: string;
