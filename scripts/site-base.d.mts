export function siteBase(env: string | undefined): string;
