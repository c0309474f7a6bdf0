/* Talking to this server's JSON API: POST a request, get the answer or a
 * Problem (the RFC 9457 body of a refusal). */
export class Problem extends Error {
    constructor(p) {
        super(p.detail || p.title || 'request refused');
        this.problem = p;
    }
}
/* POST BODY to ENDPOINT.  With ON_PROGRESS the page asks for the
 * server's event stream (text/event-stream: `progress` events, then a
 * `result`); a server without one answers plain JSON, which is fine. */
export async function post(endpoint, body, opts) {
    const o = opts || {};
    const headers = {'Content-Type': 'application/json'};
    if (o.onProgress) headers.Accept = 'text/event-stream, application/json';
    const res = await fetch('/' + endpoint, {method: 'POST', headers, body: JSON.stringify(body), signal: o.signal});
    if ((res.headers.get('Content-Type') || '').startsWith('text/event-stream'))
        return readEvents(res, o.onProgress);
    let json = null;
    try { json = await res.json(); } catch (e) { /* not JSON: below */ }
    if (!res.ok || !json) throw new Problem(json || {title: 'HTTP ' + res.status});
    return json;
}
function parseEvent(block) {
    const ev = {event: 'message', data: ''};
    for (const line of block.split(/\r?\n/)) {
        const m = /^(event|data): ?(.*)$/.exec(line);
        if (m && m[1] === 'event') ev.event = m[2];
        else if (m) ev.data += (ev.data ? '\n' : '') + m[2];
    }
    return ev;
}
async function readEvents(res, onProgress) {
    const reader = res.body.getReader();
    const decoder = new TextDecoder();
    let buffer = '';
    for (;;) {
        const {value: chunk, done} = await reader.read();
        if (done) break;
        buffer += decoder.decode(chunk, {stream: true});
        let end;
        while ((end = buffer.search(/\r?\n\r?\n/)) >= 0) {
            const ev = parseEvent(buffer.slice(0, end));
            buffer = buffer.slice(end).replace(/^\r?\n\r?\n/, '');
            if (!ev.data) continue;
            const data = JSON.parse(ev.data);
            if (ev.event === 'progress') onProgress(data);
            else if (ev.event === 'result' || ev.event === 'message') {
                if (data.type && data.status >= 400) throw new Problem(data);
                return data;
            } else if (ev.event === 'problem' || ev.event === 'error') throw new Problem(data);
        }
    }
    throw new Problem({title: 'the event stream ended without a result'});
}
