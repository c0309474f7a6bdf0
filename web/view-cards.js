/* What every card shares: its busy and out-of-date states, and the DOM
 * pieces its tables are made of. */

export const $ = (id) => document.getElementById(id);

/* A busy card says so (aria-busy, a label in its heading). */
export function busy(names, on) {
    for (const name of names) {
        const card = $('card-' + name);
        card.classList.toggle('busy', on);
        card.setAttribute('aria-busy', String(on));
    }
}
export function showStale(name, stale) {
    const card = $('card-' + name);
    card.querySelector('.stale').hidden = !stale;
    card.classList.toggle('is-stale', stale);
}

export function element(tag, text, cls) {
    const e = document.createElement(tag);
    if (text != null) e.textContent = text;
    if (cls) e.className = cls;
    return e;
}
export function button(text, label, onClick, cls) {
    const b = element('button', text, cls || 'secondary');
    b.type = 'button';
    b.setAttribute('aria-label', label);
    b.addEventListener('click', onClick);
    return b;
}
/* TABLE's head, emptied, with one column header per name of COLS. */
export function setHead(table, cols) {
    table.tHead.innerHTML = '';
    const row = table.tHead.insertRow();
    for (const c of cols) {
        const th = element('th', c);
        th.scope = 'col';
        row.appendChild(th);
    }
}
/* A body row of TABLE that starts with its row header TEXT. */
export function headedRow(table, text) {
    const tr = table.tBodies[0].insertRow();
    const th = element('th', text);
    th.scope = 'row';
    tr.appendChild(th);
    return tr;
}

/* The status line: what ran last of each kind (the response, a design
 * run, ...), the latest first, then the cards out of date.  A null TEXT
 * forgets the kind (an exact check of a response no longer shown). */
const said = new Map();
let staleCards = [];
export function say(kind, text) {
    said.delete(kind);
    if (text) said.set(kind, text);
    statusLine();
}
export function sayStale(names) {
    staleCards = names.map((n) => $('h-' + n).textContent);
    statusLine();
}
function statusLine() {
    const parts = [...said.values()].reverse();
    if (staleCards.length) parts.push(`Out of date (the inputs changed): ${staleCards.join(', ')}.`);
    $('status').textContent = parts.join(' ');
}
