/* Refusals next to their field: the API's (a Problem's JSON Pointer
 * `field` names the input) and the page's own. */
import {parseNumber} from './format.js';
import {inUserTerms} from './refusals.js';
import {$} from './view-cards.js';

/* INPUT described (ON) or no longer by the element ID, among its others
 * (a hint, a note, a refusal). */
function describe(input, id, on) {
    const ids = (input.getAttribute('aria-describedby') || '').split(' ').filter((x) => x && x !== id);
    if (on) ids.push(id);
    if (ids.length) input.setAttribute('aria-describedby', ids.join(' '));
    else input.removeAttribute('aria-describedby');
}
export function clearErrors(scope) {
    for (const el of scope.querySelectorAll('.field-error')) el.remove();
    for (const el of scope.querySelectorAll('[aria-invalid]')) {
        el.removeAttribute('aria-invalid');
        describe(el, el.id + '-error', false);
    }
    for (const el of scope.querySelectorAll('p.error')) el.textContent = '';
}
/* The enabled input whose data-ptr lists the pointer, searched in the
 * scopes in order; failing an exact match, the longest listed prefix
 * (/omega/3 -> /omega). */
export function inputFor(pointer, scopes) {
    for (const scope of scopes) {
        let best = null, bestLen = -1;
        for (const el of scope.querySelectorAll('[data-ptr]')) {
            if (el.disabled) continue;
            for (const p of el.dataset.ptr.split(' ')) {
                if (p === pointer) return el;
                if (pointer.startsWith(p + '/') && p.length > bestLen) {
                    best = el; bestLen = p.length;
                }
            }
        }
        if (best) return best;
    }
    return null;
}
/* An input edited: its refusal was of the old value. */
export function clearField(input) {
    const msg = document.getElementById(input.id + '-error');
    if (!msg) return;
    msg.remove();
    input.removeAttribute('aria-invalid');
    describe(input, msg.id, false);
}
export function markField(input, text) {
    const id = input.id + '-error';
    const old = document.getElementById(id);
    if (old) {
        if (!old.textContent.includes(text)) old.textContent += '; ' + text;
        return;
    }
    const msg = document.createElement('span');
    msg.className = 'field-error';
    msg.id = id;
    msg.setAttribute('role', 'alert');
    msg.textContent = text;
    input.setAttribute('aria-invalid', 'true');
    describe(input, id, true);
    input.closest('.field').appendChild(msg);
}
/* A time-domain request over the server's budget is a matter of the
 * number of points: say how many would do. */
function budgetAdvice(p) {
    if (p.type !== '/problems/too-large' || $('method').value !== 'time-domain') return null;
    if (!/^\/(omega|frequency_hz|periods)/.test(p.field || '')) return null;
    const points = parseNumber($('points').value) || 0;
    const steps = /needs ([0-9.e+]+) integration steps, over the limit of ([0-9.e+]+)/.exec(p.detail || '');
    const most = /at most (\d+) frequencies/.exec(p.detail || '');
    let fit = most ? Number(most[1]) : null;
    if (steps) fit = Math.max(2, Math.floor(0.95 * points * Number(steps[2]) / Number(steps[1])));
    return {input: $('points'), text: `too much computation for the time-domain method: use at most ${fit} points ` +
            `(or the equivalent method)`};
}
/* The input of SCOPES that Problem P of a request made from model M
 * blames, and the words: the user's (refusals.js) where the page has
 * them.  XI2: the ξ2 input of the form sent. */
export function placeProblem(p, scopes, m, xi2) {
    const said = m && inUserTerms(p, m, xi2);
    const own = said && said.id && $(said.id);
    const input = own && !own.disabled ? own : p.field ? inputFor(p.field, scopes) : null;
    return {input, text: said ? said.text : p.detail || p.title};
}
/* ERR of a request made from model M next to the input it blames in
 * SCOPES, else in FALLBACK. */
export function showError(err, scopes, fallback, m) {
    if (err.name === 'AbortError') return;
    const p = err.problem || {detail: String(err.message || err)};
    const advice = budgetAdvice(p);
    if (advice) { markField(advice.input, advice.text); return; }
    const {input, text} = placeProblem(p, scopes, m);
    if (!input) {
        fallback.textContent = text + (p.field ? ' (' + p.field + ')' : '');
        return;
    }
    markField(input, text);
}
/* The page's own refusals, [id, message]. */
export function showLocalErrors(errors) {
    for (const [id, text] of errors) markField($(id), text);
}
/* Plausibility notes ([id, text], model.js): beside their field, not
 * refusals; those of a previous reading go. */
export function showNotes(notes) {
    for (const el of document.querySelectorAll('.field-note')) {
        const input = $(el.id.replace(/-note$/, ''));
        describe(input, el.id, false);
        el.remove();
    }
    for (const [id, text] of notes) {
        const input = $(id);
        const note = document.createElement('span');
        note.className = 'field-note';
        note.id = id + '-note';
        note.textContent = 'Check: ' + text;
        describe(input, note.id, true);
        input.closest('.field').appendChild(note);
    }
}
