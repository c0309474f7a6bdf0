/* ftmd design page: forms -> POST to this server's JSON API -> uPlot charts.
 * Plain JS, no framework and no build step: the page is small, and every
 * file it loads is embedded in ftmd-server.  uPlot was chosen because it is
 * one 50 kB file with no dependencies, draws thousands of points on a canvas
 * quickly, and has hover read-outs (its legend), zoom and click hooks built in.
 *
 * Every answer is kept in the API's nondimensional form and drawn through a
 * "view" (the scales of the current units), so that switching units
 * converts every card instead of discarding it.  Each card remembers the
 * key of the inputs it was computed from; when the inputs no longer match,
 * the card says so and offers a refresh.  Validation is the API's: a
 * refusal is shown next to the input its JSON Pointer (`field`) names.
 * Beside it: format.js (numbers and ticks), api.js (requests, the event
 * stream), derive.js (stroke, friction force, differences). */
'use strict';
(function () {
    const F = window.ftmdFormat;
    const {post} = window.ftmdApi;
    const {strokeOf, frictionOf, second, first} = window.ftmdDerive;
    const $ = (id) => document.getElementById(id);
    const ND = ['r', 'omega_a', 'xi1', 'xi2', 'mu', 'fe'];
    const COLORS = {
        stick: '#1f5fbf', slip: '#d9480f', none: '#6b6b6b', y2: '#2b8a3e', stroke: '#862e9c',
        force: '#8a5a00', acc: '#0b7285', mu: '#7048e8', target: '#c92a2a', exact: '#111',
    };
    /* Curves of several designs: colour and line style both differ. */
    const PALETTE = ['#1f5fbf', '#d9480f', '#2b8a3e', '#862e9c', '#0b7285', '#8a5a00', '#c2255c', '#495057'];
    const DASHES = [[], [8, 4], [2, 3], [12, 3, 2, 3], [4, 4], [1, 2], [16, 4], [6, 2, 2, 2]];
    const CRITERIA = {
        'equal-resonance': {name: 'equal resonance', body: () => ({criterion: 'equal-resonance'})},
        'minmax': {name: 'min-max', body: (xi2) => ({criterion: 'minmax', xi2})},
        'exact-minmax': {name: 'exact min-max', body: (xi2) => ({criterion: 'exact-minmax', xi2})},
        'hybrid': {name: 'hybrid (ξ2 optimised)', body: () => ({criterion: 'exact-minmax', xi2: 'optimize'})},
    };
    /* Robustness sweep: force levels (× the design force) and absorber
     * detunings (ωa × 1 + δ); the peak is searched over this ω band. */
    const FORCE_LEVELS = [0.25, 0.35, 0.5, 0.7, 1, 1.4, 2, 2.8, 4];
    const DETUNINGS = [-0.1, -0.075, -0.05, -0.025, 0, 0.025, 0.05, 0.075, 0.1];
    const WIDE_BAND = {from: 0.3, to: 2.5, points: 881};
    /* Exact check: at most this many time-domain points (the server's
     * step budget; the equivalent curve keeps its own resolution). */
    const EXACT_POINTS = 81;

    const plots = {};          /* uPlot instances by name */
    const drawn = {};          /* the arguments of each plot's last draw */
    const state = {
        response: null,        /* {answer, model} of the last /response */
        exact: null,           /* {answer, indices} of the last exact check */
        sim: null,             /* {answer, model} */
        atUser: false,         /* the time-history frequency was chosen by the user */
        designs: null,         /* {kind, rows, baseline, model} */
        pins: [],              /* [{label, sys, exactPeak}] */
        compare: null,         /* {answers, model} */
        robust: null,          /* {force: [...], detune: [...], model} */
        version: null,
    };

    const si = () => $('units-si').checked;
    const r9 = (v) => (typeof v === 'number' && Number.isFinite(v) ? Number(v.toPrecision(9)) : v);
    const shown = (v) => String(r9(v));

    /* ---- reading the forms --------------------------------------------- */

    /* A nondimensional input as sent: a number (decimal comma accepted);
     * text that is no number is sent as typed so that the API names what
     * is wrong with it; an empty input is left out. */
    function value(id) {
        const n = F.parseNumber($(id).value);
        if (n === null) return undefined;
        return Number.isNaN(n) ? $(id).value.trim() : n;
    }
    function pick(prefix, names) {
        const o = {};
        for (const n of names) {
            const v = value(prefix + n);
            if (v !== undefined) o[n] = v;
        }
        return o;
    }

    /* The SI inputs are converted by the page (natural frequency and
     * damping ratio to k and c), so they must be numbers: [id, message]
     * refusals for those that are not. */
    function siNumbers(errors) {
        const need = (id, optional) => {
            const n = F.parseNumber($(id).value);
            if (n === null && optional) return null;
            if (n === null || Number.isNaN(n)) {
                errors.push([id, n === null ? 'required' : `"${$(id).value.trim()}" is not a number`]);
                return NaN;
            }
            return n;
        };
        const v = {
            m1: need('si-m1'), f1: need('si-f1'), zeta1: need('si-zeta1'), force: need('si-force'),
            m2: need('si-m2'), f2: need('si-f2'), zeta2: need('si-zeta2'), slip: need('si-slip'),
            normal: need('si-normal', true),
        };
        if (v.f1 <= 0) errors.push(['si-f1', 'the natural frequency must be > 0 Hz']);
        if (v.f2 <= 0) errors.push(['si-f2', 'the natural frequency must be > 0 Hz']);
        if (v.normal !== null && v.normal <= 0) errors.push(['si-normal', 'the normal force must be > 0 N (or left empty)']);
        return v;
    }

    /* The current inputs: the nondimensional system (sys), the SI scales
     * (null in nondimensional units), the request parts and the range. */
    function model() {
        const errors = [];
        const points = value('points');
        if (!si()) {
            const sys = pick('nd-', ND);
            const range = {from: value('nd-from'), to: value('nd-to'), points};
            return {errors, sys, scale: null, request: {system: sys}, range,
                    rangeRequest: {omega: range}};
        }
        const v = siNumbers(errors);
        const w1 = 2 * Math.PI * v.f1, w2 = 2 * Math.PI * v.f2;
        const N = v.normal === null ? v.force : v.normal;
        const k1 = v.m1 * w1 * w1;
        const physical = {
            m1: v.m1, k1, c1: 2 * (v.zeta1 / 100) * v.m1 * w1,
            m2: v.m2, k2: v.m2 * w2 * w2, c2: 2 * (v.zeta2 / 100) * v.m2 * w2,
            mu: v.slip / N, normal_force: N, force: v.force,
        };
        const sys = {r: v.m2 / v.m1, omega_a: v.f2 / v.f1, xi1: v.zeta1 / 100, xi2: v.zeta2 / 100,
                     mu: v.slip / N, fe: v.force / N};
        const hz = {from: value('si-from'), to: value('si-to'), points};
        const range = {from: typeof hz.from === 'number' ? hz.from / v.f1 : hz.from,
                       to: typeof hz.to === 'number' ? hz.to / v.f1 : hz.to, points};
        return {errors, sys, physical, range, rangeRequest: {frequency_hz: hz},
                request: {physical},
                scale: {f1: v.f1, omega1: w1, xs: N / k1, N, m1: v.m1, k1, F0: v.force}};
    }

    /* How nondimensional numbers are shown in the current units. */
    function view(scale) {
        if (!scale) {
            const id = (x) => x;
            return {si: false, freq: id, len: id, force: id, acc: id, time: id, mass: id,
                    u: {freq: '', len: '', force: '', acc: '', time: ''},
                    freqName: 'ω', lenName: (n) => `|Y${n}|`, xLabel: 'ω (nondimensional)', timeLabel: 'τ = ω1 t'};
        }
        return {si: true, freq: (w) => w * scale.f1, len: (y) => y * scale.xs, force: (f) => f * scale.N,
                acc: (a) => a * scale.xs * scale.omega1 * scale.omega1, time: (t) => t / scale.omega1,
                mass: (r) => r * scale.m1,
                u: {freq: 'Hz', len: 'm', force: 'N', acc: 'm/s²', time: 's'},
                freqName: 'f', lenName: (n) => `x${n}`, xLabel: 'f', timeLabel: 't'};
    }
    const showValue = (v, unit) => F.eng(v, unit);

    /* ---- keys: what each card was computed from ------------------------ */

    const roundAll = (o) => JSON.stringify(o, (k, v) => r9(v));
    const keys = {
        response: (m) => roundAll({sys: m.sys, scale: m.scale, range: m.range, method: $('method').value}),
        sim: (m) => roundAll({sys: m.sys, scale: m.scale, at: simAt(m)}),
        designs: (m) => (state.designs ? designKey(state.designs.kind, m) : null),
        compare: (m) => roundAll({scale: m.scale, range: m.range, pins: state.pins.map((p) => p.sys)}),
        robust: (m) => roundAll({sys: m.sys, scale: m.scale}),
    };
    keys.mulim = keys.response;
    function designKey(kind, m) {
        const s = m.sys;
        const structure = kind === 'design' ? {r: s.r, fe: s.fe, xi1: s.xi1} : {fe: s.fe, xi1: s.xi1};
        return roundAll({kind, structure, scale: m.scale, options: designOptions(kind)});
    }
    /* The time-history frequency, nondimensional. */
    function simAt(m) {
        const at = F.parseNumber($('sim-at').value);
        if (at === null || Number.isNaN(at)) return $('sim-at').value;
        return m.scale ? at / m.scale.f1 : at;
    }

    const cardNames = ['response', 'mulim', 'sim', 'designs', 'compare', 'robust'];
    const fresh = {};          /* card name -> key of what it shows */
    const refreshers = {
        response: () => compute(), mulim: () => compute(), sim: () => simulate(),
        designs: () => runDesign(state.designs.kind), compare: () => drawCompare(),
        robust: () => computeRobustness(model()),
    };
    function markStale() {
        const m = model();
        for (const name of cardNames) {
            const card = $('card-' + name);
            const stale = fresh[name] != null && fresh[name] !== keys[name](m);
            card.querySelector('.stale').hidden = !stale;
            card.classList.toggle('is-stale', stale);
        }
    }
    function setFresh(name, m) { fresh[name] = keys[name](m); markStale(); }

    /* A busy card says so (aria-busy, a label in its heading) and its
     * buttons that would start the same work are disabled meanwhile. */
    function busy(names, on) {
        for (const name of names) {
            const card = $('card-' + name);
            card.classList.toggle('busy', on);
            card.setAttribute('aria-busy', String(on));
        }
    }

    /* ---- refusals next to their field -------------------------------- */

    function clearErrors(scope) {
        for (const el of scope.querySelectorAll('.field-error')) el.remove();
        for (const el of scope.querySelectorAll('[aria-invalid]')) {
            el.removeAttribute('aria-invalid');
            el.removeAttribute('aria-describedby');
        }
        for (const el of scope.querySelectorAll('p.error')) el.textContent = '';
    }
    /* The enabled input whose data-ptr lists the pointer, searched in the
     * scopes in order; failing an exact match, the longest listed prefix
     * (/omega/3 -> /omega). */
    function inputFor(pointer, scopes) {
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
    function markField(input, text) {
        const id = input.id + '-error';
        const old = document.getElementById(id);
        if (old) { old.textContent += '; ' + text; return; }
        const msg = document.createElement('span');
        msg.className = 'field-error';
        msg.id = id;
        msg.setAttribute('role', 'alert');
        msg.textContent = text;
        input.setAttribute('aria-invalid', 'true');
        input.setAttribute('aria-describedby', id);
        input.closest('.field').appendChild(msg);
    }
    /* A time-domain request over the server's budget is a matter of the
     * number of points: say how many would do. */
    function budgetAdvice(p) {
        if (p.type !== '/problems/too-large' || $('method').value !== 'time-domain') return null;
        if (!/^\/(omega|frequency_hz|periods)/.test(p.field || '')) return null;
        const points = F.parseNumber($('points').value) || 0;
        const steps = /needs ([0-9.e+]+) integration steps, over the limit of ([0-9.e+]+)/.exec(p.detail || '');
        const most = /at most (\d+) frequencies/.exec(p.detail || '');
        let fit = most ? Number(most[1]) : null;
        if (steps) fit = Math.max(2, Math.floor(0.95 * points * Number(steps[2]) / Number(steps[1])));
        return {input: $('points'), text: `too much computation for the time-domain method: use at most ${fit} points ` +
                `(or the equivalent method)`};
    }
    function showError(err, scopes, fallback, prefix) {
        if (err.name === 'AbortError') return;
        const p = err.problem || {detail: String(err.message || err)};
        const advice = budgetAdvice(p);
        if (advice) { markField(advice.input, (prefix || '') + advice.text); return; }
        const text = (prefix || '') + (p.detail || p.title);
        const input = p.field ? inputFor(p.field, scopes) : null;
        if (!input) {
            fallback.textContent = text + (p.field ? ' (' + p.field + ')' : '');
            return;
        }
        markField(input, text);
    }
    function showLocalErrors(errors) {
        for (const [id, text] of errors) markField($(id), text);
    }

    /* ---- plots --------------------------------------------------------- */

    function plotWidth(el) { return Math.max(240, el.clientWidth); }
    function plotHeight() { return window.innerWidth < 600 ? 240 : 300; }

    /* An axis whose ticks carry the unit with a prefix (10 µm, 20 µm) and
     * never repeat. */
    function axis(label, unit, extra) {
        return Object.assign({
            label, size: window.innerWidth < 600 ? 58 : 76, labelSize: 22,
            values: (u, splits, axisIdx, space, step) => {
                const scale = u.scales[u.axes[axisIdx].scale];
                return scale.distr === 3 ? F.logTicks(splits, unit) : F.ticks(splits, step, unit);
            },
        }, extra || {});
    }

    /* Replaces the plot NAME with new series and data.  SERIES entries
     * carry their unit (for the legend read-out and the table view). */
    function draw(name, x, series, data, extra) {
        drawn[name] = {x, series, data, extra};
        const el = $('plot-' + name);
        if (plots[name]) plots[name].destroy();
        const e = extra || {};
        const scales = {x: {time: false}, y: {}};
        if (e.logX) scales.x.distr = 3;
        if (e.amplitude && $('logy').checked) scales.y.distr = 3;
        else if (e.yMax) scales.y.range = (u, min, max) => [Math.min(0, min), Math.min(max, e.yMax)];
        const logY = scales.y.distr === 3;
        if (logY) data = data.map((col, j) => (j === 0 || (series[j - 1].scale || 'y') !== 'y' ? col
                                                     : col.map((y) => (y != null && y > 0 ? y : null))));
        const axes = [axis(x.label, x.unit, {size: 40}), axis(e.yLabel || '', e.yUnit || '')];
        for (const s of e.scales || []) {
            scales[s.key] = {};
            axes.push(axis(s.label, s.unit, {scale: s.key, side: 1, grid: {show: false}}));
        }
        const opts = {
            width: plotWidth(el), height: plotHeight(),
            scales, axes,
            series: [{label: x.label, value: (u, v) => showValue(v, x.unit)}].concat(series.map((s) => Object.assign({
                width: 2, spanGaps: false, value: (u, v) => showValue(v, s.unit),
            }, s))),
            legend: {live: true},
        };
        if (e.hooks) opts.hooks = e.hooks;
        plots[name] = new uPlot(opts, data, el);
        el.dataset.version = String(Number(el.dataset.version || 0) + 1); /* for tests */
        el.setAttribute('role', 'img');
        el.setAttribute('aria-label', `${plotTitle(name)}` +
                        ` plot: ${series.map((s) => s.label).join(', ')} against ${x.label}; "Table" lists the values.`);
        renderDataTable(name);
        return plots[name];
    }
    /* A plot's title: its card's heading, and the sub-heading above it, if any. */
    function plotTitle(name) {
        const el = $('plot-' + name);
        if (el.dataset.title) return el.dataset.title;
        let head = el.previousElementSibling;
        while (head && !head.classList.contains('card-head')) head = head.previousElementSibling;
        const main = el.closest('section').querySelector('h2').textContent;
        const sub = head && head.querySelector('h3');
        return sub ? `${main}: ${sub.textContent}` : main;
    }

    /* "Show as table": the plotted numbers, as the legend shows them. */
    function renderDataTable(name) {
        const box = $('table-' + (name === 'simforce' ? 'sim' : name));
        if (!box || box.hidden) return;
        const parts = name === 'sim' || name === 'simforce' ? ['sim', 'simforce'] : [name];
        box.innerHTML = '';
        for (const part of parts) {
            const d = drawn[part];
            if (!d) continue;
            const wrap = document.createElement('div');
            wrap.className = 'table-wrap';
            wrap.tabIndex = 0;
            wrap.setAttribute('role', 'region');
            const table = document.createElement('table');
            const title = `${plotTitle(part)}: values of the plot`;
            wrap.setAttribute('aria-label', title);
            table.createCaption().textContent = title;
            const head = table.createTHead().insertRow();
            for (const s of [{label: d.x.label, unit: d.x.unit}].concat(d.series)) {
                const th = document.createElement('th');
                th.scope = 'col';
                th.textContent = s.label + (s.unit ? ` (${s.unit})` : '');
                head.appendChild(th);
            }
            const body = table.createTBody();
            d.data[0].forEach((xv, i) => {
                const tr = body.insertRow();
                tr.insertCell().textContent = showValue(xv, d.x.unit);
                d.series.forEach((s, j) => { tr.insertCell().textContent = d.data[j + 1][i] == null ? '' : showValue(d.data[j + 1][i], s.unit); });
            });
            wrap.appendChild(table);
            box.appendChild(wrap);
        }
    }

    /* Splits ys into one array per regime (null elsewhere); each stretch is
     * carried one point into the next so that the curve stays connected. */
    function splitByRegime(ys, regime) {
        const stick = ys.map(() => null), slip = ys.map(() => null);
        for (let i = 0; i < ys.length; i++) {
            const own = regime[i] === 'stick' ? stick : slip;
            own[i] = ys[i];
            if (i + 1 < ys.length && regime[i + 1] !== regime[i]) own[i + 1] = ys[i + 1];
        }
        return {stick, slip};
    }

    /* A click (not the end of a drag-to-zoom) on the response plot
     * simulates at the frequency under the cursor. */
    function onClickAt(u) {
        let down = null;
        u.over.addEventListener('mousedown', (e) => { down = e.clientX; });
        u.over.addEventListener('click', (e) => {
            if (down === null || Math.abs(e.clientX - down) > 3) return;
            const at = u.posToVal(e.clientX - u.over.getBoundingClientRect().left, 'x');
            $('sim-at').value = shown(Number(at.toPrecision(6)));
            state.atUser = true;
            simulate();
        });
        u.over.style.cursor = 'crosshair';
    }

    function renderResponse() {
        if (!state.response) return;
        const {answer: a, model: m} = state.response;
        const v = view(m.scale);
        const x = a.omega.map(v.freq);
        const y1 = a.y1.map(v.len);
        const split = splitByRegime(y1, a.regime);
        const L = v.lenName;
        const series = [
            {label: `${L(2)} absorber`, stroke: COLORS.y2, width: 1, unit: v.u.len},
            {label: `${L(1)} without FTMD`, stroke: COLORS.none, dash: [2, 4], unit: v.u.len},
            {label: `${L(1)} with FTMD, stick (solid)`, stroke: COLORS.stick, unit: v.u.len},
            {label: `${L(1)} with FTMD, slip (dashed)`, stroke: COLORS.slip, dash: [8, 4], unit: v.u.len},
            {label: 'stroke |x2 − x1|', stroke: COLORS.stroke, dash: [4, 2], width: 1.5, unit: v.u.len},
            {label: 'friction force', stroke: COLORS.force, dash: [12, 3, 2, 3], width: 1.5, scale: 'F', unit: v.u.force},
        ];
        const data = [x, a.y2.map(v.len), a.y1_uncontrolled.map((y) => (y == null ? null : v.len(y))),
                      split.stick, split.slip, strokeOf(a).map(v.len), frictionOf(a).map(v.force)];
        const scales = [{key: 'F', label: 'friction force', unit: v.u.force}];
        if ($('accel').checked) {
            series.push({label: 'primary acceleration', stroke: COLORS.acc, dash: [1, 3], width: 2, scale: 'A', unit: v.u.acc});
            data.push(a.omega.map((w, i) => v.acc(w * w * a.y1[i])));
            scales.push({key: 'A', label: 'acceleration', unit: v.u.acc});
        }
        if (state.exact) {
            const ex = state.exact;
            const pts = x.map(() => null);
            ex.indices.forEach((idx, j) => { pts[idx] = v.len(ex.answer.y1[j]); });
            series.push({label: `${L(1)} exact (time domain)`, stroke: COLORS.exact, width: 0, unit: v.u.len,
                         paths: () => null, points: {show: true, size: 7, fill: COLORS.exact}});
            data.push(pts);
        }
        /* The uncontrolled resonance is ~1/(2 ξ1) times higher: clip it
         * above the curves with the absorber so that those stay readable. */
        const top = Math.max(...[1, 3, 4, 5].flatMap((j) => data[j].filter((y) => y != null)));
        draw('response', {label: v.xLabel, unit: v.u.freq}, series, data,
             {amplitude: true, yLabel: 'amplitude', yUnit: v.u.len, scales, hooks: {ready: [onClickAt]}, yMax: 1.15 * top});
        const pk = a.peak;
        $('peak').textContent = `Peak ${L(1)} = ${showValue(v.len(pk.y1), v.u.len)} at ${v.freqName} = ` +
            `${showValue(v.freq(pk.omega), v.u.freq)} (${a.method} method)` +
            (v.si ? `; |Y1| = ${F.eng(pk.y1, '')}, ω = ${F.eng(pk.omega, '')}.` : '.') +
            ` Largest stroke ${showValue(v.len(Math.max(...strokeOf(a))), v.u.len)}` +
            (v.si ? `; slip force μN = ${showValue(v.force(a.system.mu), 'N')}.` : `; slip force μ = ${F.eng(a.system.mu, '')}.`);
        renderExactReadout();
        rangeGuard(a, v);
        renderMulim();
    }

    function renderExactReadout() {
        const ex = state.exact;
        if (!ex || !state.response) { $('exact-readout').textContent = ''; return; }
        const v = view(state.response.model.scale), a = state.response.answer;
        const diff = (ex.answer.peak.y1 / a.peak.y1 - 1) * 100;
        const bad = ex.answer.converged.filter((c) => !c).length;
        $('exact-readout').textContent = `Exact check (time domain, ${ex.indices.length} points): largest sampled ` +
            `${v.lenName(1)} = ${showValue(v.len(ex.answer.peak.y1), v.u.len)} at ${v.freqName} = ` +
            `${showValue(v.freq(ex.answer.peak.omega), v.u.freq)}, ${diff >= 0 ? '+' : ''}${diff.toFixed(1)} % ` +
            `against the ${a.method} peak` + (bad ? `; ${bad} points did not converge.` : '.');
    }

    /* Range guard: a sampled maximum on the first or last point means the
     * true peak may lie outside the range. */
    function rangeGuard(a, v) {
        let top = 0;
        a.y1.forEach((y, i) => { if (y > a.y1[top]) top = i; });
        const edge = top === 0 ? 'lower' : top === a.y1.length - 1 ? 'upper' : null;
        $('range-guard').hidden = !edge;
        if (!edge) return;
        $('range-guard-text').textContent = `The highest point lies on the ${edge} edge of the range ` +
            `(${v.freqName} = ${showValue(v.freq(a.omega[top]), v.u.freq)}): the true peak may lie outside it, ` +
            'so the peak shown is only a lower bound.';
        $('widen').dataset.edge = edge;
    }
    function widen() {
        const lo = si() ? 'si-from' : 'nd-from', hi = si() ? 'si-to' : 'nd-to';
        const from = F.parseNumber($(lo).value), to = F.parseNumber($(hi).value);
        const w = to - from;
        if ($('widen').dataset.edge === 'lower') $(lo).value = shown(Math.max(from / 2, from - w / 2));
        else $(hi).value = shown(to + w / 2);
        return compute();
    }

    function renderMulim() {
        const {answer: a, model: m} = state.response;
        const v = view(m.scale);
        const lim = splitByRegime(a.mu_limit, a.regime);
        draw('mulim', {label: v.xLabel, unit: v.u.freq}, [
            {label: 'μ (chosen)', stroke: COLORS.mu, dash: [6, 4], unit: ''},
            {label: 'μlim, stick (solid)', stroke: COLORS.stick, unit: ''},
            {label: 'μlim, slip (dashed)', stroke: COLORS.slip, dash: [8, 4], unit: ''},
        ], [a.omega.map(v.freq), a.omega.map(() => a.system.mu), lim.stick, lim.slip], {yLabel: 'μ'});
    }

    function renderSim() {
        if (!state.sim) return;
        const {answer: a, model: m} = state.sim;
        const v = view(m.scale), s = a.system;
        const split = splitByRegime(a.y1.map(v.len), a.regime);
        const stroke = a.y1.map((y, i) => v.len(a.y2[i] - y));
        const name = (n) => (v.si ? `x${n}` : `y${n}`);
        draw('sim', {label: v.timeLabel, unit: v.u.time}, [
            {label: `${name(2)} absorber`, stroke: COLORS.y2, width: 1, unit: v.u.len},
            {label: `${name(1)} stick (solid)`, stroke: COLORS.stick, unit: v.u.len},
            {label: `${name(1)} slip (dashed)`, stroke: COLORS.slip, dash: [8, 4], unit: v.u.len},
            {label: `stroke ${name(2)} − ${name(1)}`, stroke: COLORS.stroke, dash: [4, 2], width: 1.5, unit: v.u.len},
        ], [a.t.map(v.time), a.y2.map(v.len), split.stick, split.slip, stroke], {yLabel: 'displacement', yUnit: v.u.len});
        /* Friction on the absorber from its equation of motion (5b):
         * r y2'' = r ωa² z + 2 ξ2 r ωa z' + F, z = y1 − y2; sampled second
         * differences overshoot across a stick–slip switch, and the force
         * never exceeds μ, so it is clipped there. */
        const z = a.y1.map((y, i) => y - a.y2[i]);
        const acc2 = second(a.t, a.y2), dz = first(a.t, z);
        const force = acc2.map((q, i) => (q == null ? null : Math.max(-s.mu, Math.min(s.mu,
            s.r * (q - s.omega_a * s.omega_a * z[i] - 2 * s.xi2 * s.omega_a * dz[i])))));
        const series = [{label: 'friction force on the absorber', stroke: COLORS.force, unit: v.u.force}];
        const data = [a.t.map(v.time), force.map((f) => (f == null ? null : v.force(f)))];
        const scales = [];
        if ($('accel').checked) {
            series.push({label: 'primary acceleration', stroke: COLORS.acc, dash: [1, 3], scale: 'A', unit: v.u.acc});
            data.push(second(a.t, a.y1).map((q) => (q == null ? null : v.acc(q))));
            scales.push({key: 'A', label: 'acceleration', unit: v.u.acc});
        }
        draw('simforce', {label: v.timeLabel, unit: v.u.time}, series, data, {yLabel: 'force', yUnit: v.u.force, scales});
        const st = a.steady;
        const maxStroke = Math.max(...stroke.map(Math.abs));
        $('sim-readout').textContent =
            `At ${v.freqName} = ${showValue(v.freq(a.omega), v.u.freq)}: steady amplitudes ${showValue(v.len(st.y1), v.u.len)} ` +
            `(primary), ${showValue(v.len(st.y2), v.u.len)} (absorber); largest stroke ${showValue(maxStroke, v.u.len)}; ` +
            `${st.regime} in the last period; ${a.events.stick} stick and ${a.events.slip} slip ` +
            `events; ${st.converged ? 'converged' : 'NOT converged'} after ${st.periods} periods.`;
    }

    /* ---- actions ------------------------------------------------------- */

    function setStatus(text) { $('status').textContent = text; }
    let computeRun = 0;

    /* Compute: the response, then everything that follows the system (the
     * time history and the robustness), so that no card is left behind. */
    async function compute() {
        clearErrors($('system-form'));
        const m = model();
        if (m.errors.length) {
            showLocalErrors(m.errors);
            setStatus('Refused: see the marked field. The cards still show the last computation, marked out of date.');
            return null;
        }
        const run = ++computeRun;
        $('compute').disabled = true;
        busy(['response', 'mulim'], true);
        setStatus('Computing…');
        try {
            const a = await post('response', Object.assign({}, m.request, m.rangeRequest, {method: $('method').value}));
            if (run !== computeRun) return null;
            state.response = {answer: a, model: m};
            state.exact = null;
            renderResponse();
            setFresh('response', m);
            setFresh('mulim', m);
            const notes = [];
            if (a.ambiguous) notes.push(`${a.ambiguous.length} frequencies with two slip roots (check with time domain)`);
            if (a.converged && a.converged.includes(false)) notes.push('some frequencies did not converge');
            setStatus(`${a.omega.length} points, ${a.method} method.` + (notes.length ? ' ' + notes.join('; ') + '.' : ''));
            saveUrl();
            if (!state.atUser) $('sim-at').value = shown(Number(view(m.scale).freq(a.peak.omega).toPrecision(6)));
            await Promise.all([simulate(), computeRobustness(m)]);
            return a;
        } catch (e) {
            setStatus('Refused: see the marked field. The cards still show the last computation, marked out of date.');
            showError(e, [$('system-form')], $('system-error'));
            return null;
        } finally {
            if (run === computeRun) {
                busy(['response', 'mulim'], false);
                $('compute').disabled = false;
                markStale();
            }
        }
    }

    /* The exact check: a time-domain response on a subset of the response
     * frequencies, drawn as points over the equivalent curve. */
    async function exactCheck() {
        if (!state.response) return;
        const {answer: a, model: m} = state.response;
        const step = Math.max(1, Math.ceil(a.omega.length / EXACT_POINTS));
        const indices = a.omega.map((_, i) => i).filter((i) => i % step === 0 || i === a.omega.length - 1);
        const freqs = m.scale ? {frequency_hz: indices.map((i) => a.frequency_hz[i])} : {omega: indices.map((i) => a.omega[i])};
        $('exact-check').disabled = true;
        busy(['response'], true);
        $('exact-readout').textContent = 'Exact check running…';
        try {
            const ex = await post('response', Object.assign({}, m.request, freqs, {method: 'time-domain'}));
            if (state.response.answer !== a) return;
            state.exact = {answer: ex, indices};
            renderResponse();
        } catch (e) {
            $('exact-readout').textContent = 'Exact check refused: ' + (e.message || e);
        } finally {
            busy(['response'], false);
            $('exact-check').disabled = false;
        }
    }

    let simRun = 0;
    async function simulate() {
        clearErrors($('sim-form'));
        const m = model();
        if (m.errors.length) return;
        const at = value('sim-at');
        const run = ++simRun;
        $('simulate').disabled = true;
        busy(['sim'], true);
        try {
            const a = await post('simulate', Object.assign({}, m.request, m.scale ? {frequency_hz: at} : {omega: at}));
            if (run !== simRun) return;
            state.sim = {answer: a, model: m};
            renderSim();
            setFresh('sim', m);
            saveUrl();
        } catch (e) {
            /* The page asks for the default periods: a budget refusal
             * there is a matter of the frequency. */
            if (e.problem && e.problem.field === '/periods')
                markField($('sim-at'), 'too many integration steps for the server at this frequency: choose a higher one');
            else showError(e, [$('sim-form'), $('system-form')], $('sim-error'));
        } finally {
            if (run === simRun) { busy(['sim'], false); $('simulate').disabled = false; }
        }
    }

    /* ---- designs ------------------------------------------------------- */

    const DESIGN_BOXES = {design: ['des-c-er', 'des-c-mm', 'des-c-ex', 'des-c-hy'], inverse: ['inv-c-er', 'inv-c-mm', 'inv-c-ex']};
    function designOptions(kind) {
        const p = kind === 'design' ? 'des-' : 'inv-';
        return {criteria: DESIGN_BOXES[kind].filter((id) => $(id).checked).map((id) => $(id).value),
                xi2: $(p + 'xi2').value, robust: kind === 'design' && $('des-robust').checked,
                range: [$('des-range-from').value, $('des-range-to').value],
                target: kind === 'inverse' ? $(si() ? 'inv-max' : 'inv-ya').value : null};
    }

    /* The request of one criterion's design, from the system form and the panel. */
    function designBody(kind, key, m) {
        const p = kind === 'design' ? 'des-' : 'inv-';
        let xi2 = value(p + 'xi2');
        if (m.scale && typeof xi2 === 'number') xi2 /= 100;
        const body = CRITERIA[key].body(xi2 === undefined ? 0 : xi2);
        if (m.scale) {
            const ph = m.physical;
            body.physical = {m1: ph.m1, k1: ph.k1, c1: ph.c1, normal_force: ph.normal_force, force: ph.force};
            if (kind === 'design') body.physical.m2 = ph.m2;
            else {
                const mm = value('inv-max');
                body.physical.max_displacement = typeof mm === 'number' ? mm / 1000 : mm;
            }
        } else {
            Object.assign(body, pick('nd-', kind === 'design' ? ['r', 'fe', 'xi1'] : ['fe', 'xi1']));
            if (kind === 'inverse') body.ya = value('inv-ya');
        }
        /* The range is in % of the design force, the same in both units. */
        if (kind === 'design' && $('des-robust').checked && key !== 'equal-resonance') {
            const force = m.scale ? m.scale.F0 : m.sys.fe;
            const at = (id) => { const p = value(id); return typeof p === 'number' ? force * p / 100 : p; };
            const range = {from: at('des-range-from'), to: at('des-range-to')};
            if (m.scale) body.force_range = range; else body.fe_range = range;
        }
        return body;
    }

    /* A refusal in the designer's terms: a missing server feature says so;
     * an unreachable SI target says it in millimetres and kilonewtons. */
    const NOT_OFFERED = 'not offered by this server (its API does not know this criterion yet)';
    function designRefusal(e, key, kind, m) {
        const p = e.problem || {};
        if ((p.field === '/criterion' || (p.field === '/xi2' && key === 'hybrid')) && p.type === '/problems/invalid-field')
            return NOT_OFFERED;
        if (m.scale && kind === 'inverse' && p.type === '/problems/no-solution') {
            const v = view(m.scale);
            return `no absorber of this kind keeps x1 under ${$('inv-max').value} mm with F0 = ` +
                   `${showValue(m.scale.F0, 'N')} on this structure (f1 = ${F.eng(m.scale.f1, 'Hz')}, ` +
                   `ζ1 = ${F.eng(m.sys.xi1 * 100, '%')}); allow a larger amplitude or add damping. ` +
                   `(API: ${p.detail}; there ya = x1/x_s with x_s = N/k1 = ${showValue(v.len(1), 'm')}.)`;
        }
        return p.detail || e.message;
    }

    let designRun = {design: null, inverse: null};
    async function runDesign(kind) {
        const form = $(kind + '-form');
        clearErrors(form);
        clearErrors($('system-form'));
        const m = model();
        if (m.errors.length) { showLocalErrors(m.errors); return; }
        const opts = designOptions(kind);
        if (!opts.criteria.length) { $(kind + '-error').textContent = 'choose at least one criterion'; return; }
        if (designRun[kind]) designRun[kind].abort();
        const controller = new AbortController();
        designRun[kind] = controller;
        const run = $('run-' + kind), cancel = $('cancel-' + kind);
        const progress = {}; /* criterion -> fraction */
        const showProgress = () => {
            const known = Object.values(progress);
            const bar = $(kind + '-progress-bar');
            if (known.length) bar.value = known.reduce((s, f) => s + f, 0) / opts.criteria.length;
            else bar.removeAttribute('value'); /* indeterminate: no event stream */
        };
        run.disabled = true;
        cancel.hidden = false;
        $(kind + '-progress').hidden = false;
        $(kind + '-progress-text').textContent = 'computing…';
        showProgress();
        busy(['designs'], true);
        try {
            const rows = await Promise.all(opts.criteria.map(async (key) => {
                const onProgress = (ev) => {
                    progress[key] = ev.fraction;
                    showProgress();
                    if (ev.best_peak != null) $(kind + '-progress-text').textContent =
                        `${CRITERIA[key].name}: ${Math.round(ev.fraction * 100)} %, best peak so far ${F.eng(ev.best_peak, '')}`;
                };
                try {
                    const answer = await post(kind === 'design' ? 'design' : 'inverse-design', designBody(kind, key, m),
                                              {signal: controller.signal, onProgress});
                    return {key, name: CRITERIA[key].name, answer};
                } catch (e) {
                    if (e.name === 'AbortError') throw e;
                    const text = designRefusal(e, key, kind, m);
                    const p = e.problem || {};
                    const own = p.field && inputFor(p.field, [form, $('system-form')]);
                    if (own && text !== NOT_OFFERED) markField(own, `${CRITERIA[key].name}: ${text}`);
                    return {key, name: CRITERIA[key].name, error: `${text}`};
                }
            }));
            const baseline = await baselineOf(kind, rows, m, controller.signal);
            state.designs = {kind, rows, baseline, model: m};
            renderDesigns();
            setFresh('designs', m);
            await drawDesigns();
            saveUrl();
        } catch (e) {
            if (e.name !== 'AbortError') showError(e, [form, $('system-form')], $(kind + '-error'));
            else $(kind + '-error').textContent = 'Cancelled: the table shows the last finished design.';
        } finally {
            if (designRun[kind] === controller) {
                designRun[kind] = null;
                run.disabled = false;
                cancel.hidden = true;
                $(kind + '-progress').hidden = true;
                busy(['designs'], false);
                markStale();
            }
        }
    }

    /* The viscous baseline: the server's (viscous_baseline), or, from a
     * server without it, Den Hartog's closed-form tuning for an undamped
     * primary, ωa = 1/(1+r), ξ2 = √(3r / (8(1+r)³)), with its peak asked
     * from /response at μ = 0 (a linear system: the equivalent answer is
     * exact there). */
    async function baselineOf(kind, rows, m, signal) {
        const given = rows.find((r) => r.answer && r.answer.viscous_baseline);
        if (given) {
            const b = given.answer.viscous_baseline;
            return {omega_a: b.omega_a, xi2: b.xi2, r: b.r, peak: b.peak, source: 'server (optimal viscous absorber)'};
        }
        if (kind !== 'design' || typeof m.sys.r !== 'number') return null;
        const r = m.sys.r;
        const sys = Object.assign({}, m.sys, {omega_a: 1 / (1 + r), xi2: Math.sqrt(3 * r / (8 * (1 + r) ** 3)), mu: 0});
        try {
            const a = await post('response', {system: sys, omega: WIDE_BAND}, {signal});
            return {omega_a: sys.omega_a, xi2: sys.xi2, peak: a.peak, source: 'Den Hartog closed form; peak from /response at μ = 0'};
        } catch (e) {
            if (e.name === 'AbortError') throw e;
            return null;
        }
    }

    /* One table row's numbers, nondimensional: the design as applied. */
    function designSystem(d, m) {
        const s = Object.assign({}, m.sys);
        Object.assign(s, {omega_a: d.omega_a, mu: d.mu == null ? 0 : d.mu, xi2: d.xi2});
        if (d.r !== undefined) s.r = d.r;
        return s;
    }

    function designColumns(kind, v) {
        const cols = ['design'];
        if (kind === 'inverse') cols.push(v.si ? 'm2 (kg)' : 'r');
        cols.push(v.si ? 'f2 (Hz)' : 'ωa', v.si ? 'ζ2 (%)' : 'ξ2', v.si ? 'slip force μN' : 'μ');
        if (v.si) cols.push('k2', 'c2');
        cols.push(v.si ? 'peak x1, equivalent' : 'peak |Y1|, equivalent', v.si ? 'peak x1, exact' : 'peak |Y1|, exact',
                  'exact − equivalent');
        if (kind === 'inverse') cols.push(v.si ? 'target x1' : 'target ya', 'meets target (exact)');
        else cols.push(v.si ? 'without FTMD' : 'without FTMD |Y1|');
        return cols;
    }
    /* The cells of one design (raw values with their units) for the
     * screen, the CSV and the report alike. */
    function designCells(kind, d, v, m, designs) {
        const r = d.r !== undefined ? d.r : m.sys.r;
        const w1 = m.scale ? m.scale.omega1 : 1;
        const cells = [];
        if (kind === 'inverse') cells.push(v.si ? [r * m.scale.m1, 'kg'] : [r, '']);
        cells.push(v.si ? [d.omega_a * m.scale.f1, 'Hz'] : [d.omega_a, ''], v.si ? [d.xi2 * 100, '%'] : [d.xi2, ''],
                   v.si ? [(d.mu || 0) * m.scale.N, 'N'] : [d.mu || 0, '']);
        if (v.si) {
            const m2 = r * m.scale.m1, w2 = d.omega_a * w1;
            cells.push([m2 * w2 * w2, 'N/m'], [2 * d.xi2 * m2 * w2, 'N s/m']);
        }
        const exact = d.peak_exact ? d.peak_exact.y1 : (d.linear ? d.peak.y1 : null);
        cells.push([v.len(d.peak.y1), v.u.len], [exact == null ? null : v.len(exact), v.u.len],
                   [exact == null ? null : Number(((exact / d.peak.y1 - 1) * 100).toFixed(2)), '%']);
        if (kind === 'inverse') {
            const ya = designs.target;
            cells.push([ya == null ? null : v.len(ya), v.u.len]);
            const meets = d.meets_target !== undefined ? d.meets_target : (exact == null ? null : exact <= ya);
            cells.push([meets == null ? 'not checked (no exact peak)' : meets ? 'yes' : 'NO', 'text']);
        } else {
            cells.push([designs.uncontrolled == null ? null : v.len(designs.uncontrolled), v.u.len]);
        }
        return cells;
    }
    const cellText = ([val, unit]) => (unit === 'text' ? val : F.eng(val, unit));

    /* The rows of the table: each answered criterion, then the baseline. */
    function designEntries() {
        const ds = state.designs;
        const first = ds.rows.find((r) => r.answer);
        const out = ds.rows.map((row) => ({name: row.name, key: row.key, d: row.answer, error: row.error}));
        if (ds.baseline) {
            const b = ds.baseline;
            out.push({name: 'viscous baseline (Den Hartog)', key: 'baseline', source: b.source,
                      d: {omega_a: b.omega_a, xi2: b.xi2, mu: 0, r: b.r, peak: b.peak, linear: true,
                          meets_target: ds.kind === 'inverse' && first ? b.peak.y1 <= first.answer.ya : undefined}});
        }
        ds.target = first && ds.kind === 'inverse' ? first.answer.ya : null;
        ds.uncontrolled = first ? first.answer.y1_uncontrolled_peak : null;
        return out;
    }

    function renderDesigns() {
        const ds = state.designs;
        if (!ds) return;
        const m = ds.model, v = view(m.scale), kind = ds.kind;
        const table = $('design-table');
        const cols = designColumns(kind, v).concat(['actions']);
        table.tHead.innerHTML = '';
        const head = table.tHead.insertRow();
        for (const c of cols) {
            const th = document.createElement('th');
            th.scope = 'col';
            th.textContent = c;
            head.appendChild(th);
        }
        table.caption.textContent = kind === 'design'
            ? `Optimum designs for the structure and mass ratio (${v.si ? F.eng(m.sys.r * 100, '%') : 'r = ' + F.eng(m.sys.r, '')})`
            : 'Smallest absorbers that meet the target';
        const body = table.tBodies[0];
        body.innerHTML = '';
        const notes = [];
        for (const row of designEntries()) {
            const tr = body.insertRow();
            const th = document.createElement('th');
            th.scope = 'row';
            th.textContent = row.name;
            tr.appendChild(th);
            if (!row.d) {
                const td = tr.insertCell();
                td.colSpan = cols.length - 1;
                td.className = 'error';
                td.textContent = row.error;
                continue;
            }
            if (row.key === 'baseline') tr.className = 'baseline';
            const cells = designCells(kind, row.d, v, m, ds);
            for (const c of cells) {
                const td = tr.insertCell();
                td.textContent = cellText(c);
                if (c[1] === 'text' && c[0] === 'NO') td.className = 'over';
            }
            if (!row.d.peak_exact && !row.d.linear) notes.push(row.name);
            const actions = tr.insertCell();
            actions.className = 'actions';
            actions.append(button('Apply', `Apply the ${row.name} design to the response`, () => applyDesign(row.d, m, row.name), 'apply'),
                           button('Pin', `Pin the ${row.name} design for the side-by-side comparison`,
                                  () => pin(row.name, designSystem(row.d, m), row.d), 'pin'));
        }
        const parts = [];
        if (notes.length) parts.push(`No exact peak from this server for ${notes.join(', ')}: Apply a design, then use ` +
                                     '"Exact check" on the response to compare with the exact time-domain solution.');
        if (ds.baseline) parts.push(`Viscous baseline: ${ds.baseline.source}; μ = 0, so its peak is exact.`);
        parts.push('Equal resonance designs for the stuck amplitude; its slipping peak can be higher (docs/physics.md §5).');
        $('design-notes').textContent = parts.join(' ');
    }

    function button(text, label, onClick, cls) {
        const b = document.createElement('button');
        b.type = 'button';
        b.className = cls || 'secondary';
        b.textContent = text;
        b.setAttribute('aria-label', label);
        b.addEventListener('click', onClick);
        return b;
    }

    /* Overlay of the designs' primary amplitude on the response frequencies. */
    async function drawDesigns() {
        const ds = state.designs;
        const entries = designEntries().filter((e) => e.d);
        if (!entries.length) return;
        const m = ds.model, v = view(m.scale);
        try {
            const answers = await Promise.all(entries.map((e) => post('response', {
                system: designSystem(e.d, m), omega: m.range, method: 'equivalent'})));
            const x = answers[0].omega.map(v.freq);
            const series = entries.map((e, i) => ({label: e.name, stroke: PALETTE[i % PALETTE.length],
                                                  dash: DASHES[i % DASHES.length], unit: v.u.len}));
            const data = [x].concat(answers.map((a) => a.y1.map(v.len)));
            if (ds.kind === 'design') {
                series.push({label: 'without FTMD', stroke: COLORS.none, dash: [2, 4], width: 1, unit: v.u.len});
                data.push(answers[0].y1_uncontrolled.map((y) => (y == null ? null : v.len(y))));
            } else {
                series.push({label: 'target', stroke: COLORS.target, dash: [2, 3], unit: v.u.len});
                data.push(x.map(() => v.len(ds.target)));
            }
            /* Without the absorber the peak is ~1/(2 ξ1) times higher: cut
             * the axis above the designs' peaks so that they can be told apart. */
            const peaks = entries.map((e) => v.len(e.d.peak.y1));
            draw('designs', {label: v.xLabel, unit: v.u.freq}, series, data,
                 {amplitude: true, yLabel: v.lenName(1), yUnit: v.u.len, yMax: 2 * Math.max(...peaks)});
        } catch (e) {
            showError(e, [$('system-form')], $(ds.kind + '-error'));
        }
    }

    function applyDesign(d, m, name) {
        state.applied = name;
        state.appliedDesign = {sys: designSystem(d, m), robustness: d.robustness};
        /* six digits: a relative change of 1e-6 moves no peak visibly */
        const set = (id, val) => { $(id).value = String(Number(val.toPrecision(6))); };
        if (si()) {
            set('si-f2', d.omega_a * m.scale.f1);
            set('si-zeta2', d.xi2 * 100);
            set('si-slip', (d.mu || 0) * m.scale.N);
            if (d.r !== undefined) { set('si-m2', d.r * m.scale.m1); set('si-ratio', d.r * 100); }
        } else {
            $('nd-omega_a').value = String(d.omega_a);
            $('nd-mu').value = String(d.mu || 0);
            $('nd-xi2').value = String(d.xi2);
            if (d.r !== undefined) $('nd-r').value = String(d.r);
        }
        updateDerived();
        markStale();
        return compute().then(() => $('h-response').scrollIntoView());
    }

    /* ---- pinned designs side by side ----------------------------------- */

    function pin(label, sys, design) {
        const n = state.pins.filter((p) => p.label.startsWith(label)).length;
        state.pins.push({label: n ? `${label} (${n + 1})` : label, sys,
                         exactPeak: design && design.peak_exact ? design.peak_exact.y1 : design && design.linear ? design.peak.y1 : null});
        return drawCompare();
    }
    async function drawCompare() {
        const m = model();
        const table = $('compare-table');
        table.tBodies[0].innerHTML = '';
        table.tHead.innerHTML = '';
        if (!state.pins.length) {
            if (plots.compare) { plots.compare.destroy(); delete plots.compare; delete drawn.compare; }
            fresh.compare = null;
            markStale();
            return;
        }
        if (m.errors.length) return;
        busy(['compare'], true);
        try {
            const answers = await Promise.all(state.pins.map((p) => post('response', {system: p.sys, omega: m.range})));
            state.compare = {answers, model: m};
            renderCompare();
            setFresh('compare', m);
        } catch (e) {
            $('compare-hint').textContent = 'Refused: ' + (e.message || e);
        } finally {
            busy(['compare'], false);
        }
    }
    function compareRows() {
        const {answers, model: m} = state.compare;
        const v = view(m.scale);
        return state.pins.map((p, i) => {
            const a = answers[i];
            return {label: p.label, cells: [
                v.si ? [p.sys.r * m.scale.m1, 'kg'] : [p.sys.r, ''],
                v.si ? [p.sys.omega_a * m.scale.f1, 'Hz'] : [p.sys.omega_a, ''],
                v.si ? [p.sys.xi2 * 100, '%'] : [p.sys.xi2, ''],
                [v.force(p.sys.mu), v.u.force],
                [v.len(a.peak.y1), v.u.len], [p.exactPeak == null ? null : v.len(p.exactPeak), v.u.len],
                [v.len(Math.max(...strokeOf(a))), v.u.len]]};
        });
    }
    function compareColumns(v) {
        return ['design', v.si ? 'mass m2' : 'r', v.si ? 'f2' : 'ωa', v.si ? 'ζ2' : 'ξ2', v.si ? 'slip force μN' : 'slip force μ',
                'peak in range (equiv.)', 'exact peak (its design)', 'largest stroke'];
    }
    function renderCompare() {
        if (!state.compare || state.compare.answers.length !== state.pins.length) return;
        const {answers, model: m} = state.compare;
        const v = view(m.scale);
        const table = $('compare-table');
        table.tHead.innerHTML = '';
        const hr = table.tHead.insertRow();
        for (const c of compareColumns(v).concat(['actions'])) {
            const th = document.createElement('th');
            th.scope = 'col';
            th.textContent = c;
            hr.appendChild(th);
        }
        const body = table.tBodies[0];
        body.innerHTML = '';
        compareRows().forEach((row, i) => {
            const tr = body.insertRow();
            const th = document.createElement('th');
            th.scope = 'row';
            th.textContent = row.label;
            tr.appendChild(th);
            for (const c of row.cells) tr.insertCell().textContent = cellText(c);
            tr.insertCell().appendChild(button('Unpin', `Unpin ${row.label}`, () => {
                state.pins.splice(i, 1);
                drawCompare();
            }));
        });
        const x = answers[0].omega.map(v.freq);
        draw('compare', {label: v.xLabel, unit: v.u.freq}, state.pins.map((p, i) => ({
            label: p.label, stroke: PALETTE[i % PALETTE.length], dash: DASHES[i % DASHES.length], unit: v.u.len,
        })), [x].concat(answers.map((a) => a.y1.map(v.len))), {amplitude: true, yLabel: v.lenName(1), yUnit: v.u.len});
    }

    /* ---- robustness ---------------------------------------------------- */

    let robustRun = 0;
    async function computeRobustness(m) {
        if (m.errors.length || typeof m.sys.fe !== 'number') return;
        const run = ++robustRun;
        busy(['robust'], true);
        const peakOf = (sys) => post('response', {system: sys, omega: WIDE_BAND}).then((a) => a.peak.y1 / sys.fe);
        try {
            const [force, detune] = await Promise.all([
                Promise.all(FORCE_LEVELS.map((k) => peakOf(Object.assign({}, m.sys, {fe: m.sys.fe * k})))),
                Promise.all(DETUNINGS.map((d) => peakOf(Object.assign({}, m.sys, {omega_a: m.sys.omega_a * (1 + d)})))),
            ]);
            if (run !== robustRun) return;
            state.robust = {force, detune, model: m};
            renderRobust();
            setFresh('robust', m);
        } catch (e) {
            if (run === robustRun) $('robust-readout').textContent = 'Robustness not computed: ' + (e.message || e);
        } finally {
            if (run === robustRun) busy(['robust'], false);
        }
    }
    /* The server's exact robustness of the applied design, when it sent
     * one and the system is still that design (to the six digits Apply
     * writes). */
    function serverRobustness(sys) {
        const ap = state.appliedDesign;
        if (!ap || !ap.robustness) return null;
        const same = ND.every((k) => Math.abs(sys[k] - ap.sys[k]) <= 1e-5 * Math.max(Math.abs(ap.sys[k]), 1e-12));
        return same ? ap.robustness : null;
    }
    function renderRobust() {
        if (!state.robust) return;
        const {force, detune, model: m} = state.robust;
        const v = view(m.scale);
        const fe = m.sys.fe;
        const levels = FORCE_LEVELS.map((k) => v.force(fe * k));
        const design = FORCE_LEVELS.map((k, i) => (k === 1 ? force[i] : null));
        let data = [levels, force, design];
        const series = [
            {label: 'amplification (equivalent)', stroke: COLORS.stick, unit: ''},
            {label: 'design force', stroke: COLORS.target, width: 0, paths: () => null, points: {show: true, size: 12, fill: COLORS.target}, unit: ''},
        ];
        const exact = serverRobustness(m.sys);
        if (exact) {
            data = uPlot.join([data, [exact.fe.map(v.force), exact.amplification]]);
            series.push({label: 'exact (server, design answer)', stroke: COLORS.exact, width: 0, paths: () => null,
                         points: {show: true, size: 8}, unit: ''});
        }
        draw('robust', {label: v.si ? 'force amplitude F0' : 'force ratio fe', unit: v.u.force}, series, data,
             {logX: true, yLabel: 'peak x1 / (F0/k1)', yUnit: ''});
        draw('detune', {label: 'absorber detuning', unit: '%'}, [
            {label: 'amplification (equivalent)', stroke: COLORS.slip, dash: [8, 4], unit: ''},
            {label: 'as designed', stroke: COLORS.target, width: 0, paths: () => null, points: {show: true, size: 12, fill: COLORS.target}, unit: ''},
        ], [DETUNINGS.map((d) => d * 100), detune, DETUNINGS.map((d, i) => (d === 0 ? detune[i] : null))],
        {yLabel: 'peak x1 / (F0/k1)', yUnit: ''});
        const worstF = Math.max(...force), worstD = Math.max(...detune);
        $('robust-readout').textContent = `At the design force the amplification is ${F.eng(force[4], '')}; ` +
            `the worst over ${showValue(levels[0], v.u.force)}–${showValue(levels[levels.length - 1], v.u.force)} is ` +
            `${F.eng(worstF, '')}, and over ±10 % detuning ${F.eng(worstD, '')}.`;
    }

    /* ---- export -------------------------------------------------------- */

    function download(name, blob) {
        const a = document.createElement('a');
        a.href = URL.createObjectURL(blob);
        a.download = name;
        document.body.appendChild(a);
        a.click();
        a.remove();
        setTimeout(() => URL.revokeObjectURL(a.href), 10000);
    }
    /* Leading comment lines: what was computed, from which inputs. */
    function csvPreamble(title, m) {
        const lines = [`# ftmd ${state.version || ''} — ${title}`.replace('  ', ' ')];
        lines.push('# system (nondimensional): ' + ND.map((k) => `${k}=${m.sys[k]}`).join(', '));
        if (m.scale) {
            const p = m.physical;
            lines.push(`# physical: m1=${p.m1} kg, k1=${p.k1} N/m, c1=${p.c1} N s/m, m2=${p.m2} kg, k2=${p.k2} N/m, ` +
                       `c2=${p.c2} N s/m, mu=${p.mu}, normal_force=${p.normal_force} N, force=${p.force} N`);
            lines.push(`# scales: x_s = N/k1 = ${m.scale.xs} m, omega1 = ${m.scale.omega1} rad/s, f1 = ${m.scale.f1} Hz`);
        }
        return lines;
    }
    const csvLine = (cells) => cells.map((c) => (/[",\n]/.test(String(c)) ? `"${String(c).replace(/"/g, '""')}"` : String(c))).join(',');

    /* The current curves, numbers as the API gave them (shortest round-trip
     * form of each double), empty where the API said null (unbounded). */
    function csv() {
        if (!state.response) return;
        const {answer: a, model: m} = state.response;
        const cols = [['omega (-)', a.omega]];
        if (a.frequency_hz) cols.push(['frequency_hz (Hz)', a.frequency_hz]);
        cols.push(['y1 (x_s)', a.y1], ['y2 (x_s)', a.y2], ['y1_uncontrolled (x_s)', a.y1_uncontrolled],
                  ['mu_limit (-)', a.mu_limit], ['regime', a.regime]);
        if (a.x1) cols.push(['x1 (m)', a.x1], ['x2 (m)', a.x2]);
        cols.push(['stroke_derived (x_s)', strokeOf(a)], ['friction_force_derived (N units of the normal force)', frictionOf(a)]);
        const lines = csvPreamble(`frequency response, ${a.method} method`, m);
        lines.push('# stroke_derived and friction_force_derived: from the equivalent-damping relations (docs/physics.md §2)');
        lines.push(csvLine(cols.map((c) => c[0])));
        for (let i = 0; i < a.omega.length; i++)
            lines.push(cols.map((c) => (c[1][i] == null ? '' : String(c[1][i]))).join(','));
        download('ftmd-response.csv', new Blob([lines.join('\n') + '\n'], {type: 'text/csv'}));
    }
    function tableCsv(name, title, columns, rows, m) {
        const lines = csvPreamble(title, m);
        lines.push(csvLine(columns));
        for (const r of rows) lines.push(csvLine([r.name].concat(r.cells.map(([val, unit]) => (val == null ? '' : unit === 'text' ? val : String(val))))));
        download(name, new Blob([lines.join('\n') + '\n'], {type: 'text/csv'}));
    }
    /* Column names with the unit of their cells (taken from the first row). */
    function withUnits(columns, rows) {
        const first = rows.find((r) => r.cells);
        return columns.map((c, j) => {
            const unit = j > 0 && first ? first.cells[j - 1][1] : '';
            return unit && unit !== 'text' && !c.includes('(') ? `${c} (${unit})` : c;
        });
    }
    function designsCsv() {
        const ds = state.designs;
        if (!ds) return;
        const m = ds.model, v = view(m.scale);
        const rows = designEntries().filter((e) => e.d).map((e) => ({name: e.name, cells: designCells(ds.kind, e.d, v, m, ds)}));
        tableCsv('ftmd-designs.csv', ds.kind === 'design' ? 'designs' : 'inverse designs',
                 withUnits(designColumns(ds.kind, v), rows), rows, m);
    }
    function compareCsv() {
        if (!state.compare || !state.pins.length) return;
        const v = view(state.compare.model.scale);
        const rows = compareRows().map((r) => ({name: r.label, cells: r.cells}));
        tableCsv('ftmd-pinned-designs.csv', 'pinned designs', withUnits(compareColumns(v), rows), rows, state.compare.model);
    }

    function png(name) {
        const u = plots[name];
        if (!u) return;
        const src = u.ctx.canvas;
        const title = plotTitle(name);
        const legend = u.series.slice(1).map((s) => s.label);
        const pad = 30 * devicePixelRatio;
        const c = document.createElement('canvas');
        c.width = src.width;
        c.height = src.height + 2 * pad;
        const g = c.getContext('2d');
        g.fillStyle = '#fff';
        g.fillRect(0, 0, c.width, c.height);
        g.fillStyle = '#000';
        g.font = `${14 * devicePixelRatio}px sans-serif`;
        g.fillText(title, 10, pad * 0.7);
        g.drawImage(src, 0, pad);
        let x = 10;
        g.font = `${11 * devicePixelRatio}px sans-serif`;
        u.series.slice(1).forEach((s, i) => {
            g.fillStyle = s._stroke || '#000';
            g.fillText('— ' + legend[i], x, c.height - pad * 0.3);
            x += g.measureText('— ' + legend[i]).width + 14;
        });
        c.toBlob((b) => download(`ftmd-${name}.png`, b), 'image/png');
    }

    /* ---- the printable report ------------------------------------------ */

    function element(tag, text, cls) {
        const e = document.createElement(tag);
        if (text != null) e.textContent = text;
        if (cls) e.className = cls;
        return e;
    }
    function buildReport() {
        const body = $('report-body');
        body.innerHTML = '';
        const m = state.response ? state.response.model : model();
        body.append(element('p', `ftmd ${state.version || '(version unknown)'}, ${new Date().toISOString().slice(0, 16).replace('T', ' ')} UTC, ` +
                                  `${m.scale ? 'SI' : 'nondimensional'} units.`));
        body.append(element('h3', 'Inputs'));
        const t = element('table');
        t.createCaption().textContent = 'The system as entered';
        const tb = t.createTBody();
        for (const input of document.querySelectorAll('#system-form input:enabled:not([type=radio]):not([type=checkbox]), #system-form select')) {
            const tr = tb.insertRow();
            const th = element('th', document.querySelector(`label[for="${input.id}"]`).textContent);
            th.scope = 'row';
            tr.append(th);
            tr.insertCell().textContent = input.tagName === 'SELECT' ? input.options[input.selectedIndex].text : (input.value || input.placeholder);
        }
        body.append(t);
        if (m.scale) body.append(element('p', $('si-derived').textContent));
        if (state.designs) {
            body.append(element('h3', state.applied ? `Chosen design: ${state.applied}; alternatives` : 'Designs'));
            const copy = $('design-table').cloneNode(true);
            copy.removeAttribute('id');
            for (const b of copy.querySelectorAll('td.actions, th:last-child')) if (b.closest('thead') || b.classList.contains('actions')) b.remove();
            body.append(copy);
        }
        body.append(element('h3', 'Method and caveats'));
        const ul = element('ul');
        for (const s of [
            `Response: ${state.response ? state.response.answer.method : '–'} method. Equivalent damping (physics.md §2) replaces friction by a ` +
            'dashpot dissipating the same energy per cycle: within about 1 % of the exact solution far from the stick–slip ' +
            'boundary, typically 5–8 % off near it. The time-domain method integrates the exact stick–slip motion.',
            state.exact ? $('exact-readout').textContent : 'No exact check was run for the response shown.',
            'Equal-resonance designs aim at the stuck amplitude; the slipping peak can exceed it. Min-max minimises the ' +
            'equivalent peak; exact min-max the exact peak.',
            'Stroke and friction force on the response: from the equivalent-damping solution; on the time history: from the ' +
            'sampled motion.',
            'Robustness: equivalent-damping peaks of the current system at scaled force and absorber tuning.',
        ]) ul.append(element('li', s));
        body.append(ul);
        body.dataset.ready = String(Date.now());
    }

    /* ---- units: switching converts ------------------------------------- */

    function setUnits() {
        const on = si();
        $('nd').hidden = $('nd').disabled = on;
        $('si').hidden = $('si').disabled = !on;
        for (const el of document.querySelectorAll('.nd-only, .si-only')) {
            const show = el.classList.contains('si-only') === on;
            el.hidden = !show;
            for (const i of el.querySelectorAll('input')) i.disabled = !show;
        }
        $('sim-at-label').textContent = on ? 'at f (Hz)' : 'at ω';
        $('des-xi2-label').textContent = on ? 'ζ2 for min-max (%)' : 'ξ2 for min-max';
        $('inv-xi2-label').textContent = on ? 'ζ2 for min-max (%)' : 'ξ2 for min-max';
        setRobust();
        updateDerived();
    }
    function setRobust() {
        for (const el of document.querySelectorAll('.robust-only')) {
            el.hidden = !$('des-robust').checked;
            for (const i of el.querySelectorAll('input')) i.disabled = el.hidden;
        }
    }

    /* Carries the system across a unit switch, both ways: the SI structure
     * (m1, f1, F0) sets the scales; everything else is converted. */
    function convertUnits(toSI) {
        const num = (id) => F.parseNumber($(id).value);
        const set = (id, v) => { if (Number.isFinite(v)) $(id).value = shown(v); };
        const m1 = num('si-m1'), f1 = num('si-f1'), F0 = num('si-force');
        if (![m1, f1, F0].every((v) => Number.isFinite(v) && v > 0)) return;
        if (toSI) {
            const s = Object.fromEntries(ND.map((k) => [k, num('nd-' + k)]));
            if (!ND.every((k) => Number.isFinite(s[k]))) return;
            const N = F0 / s.fe;
            set('si-zeta1', s.xi1 * 100); set('si-ratio', s.r * 100); set('si-m2', s.r * m1);
            set('si-f2', s.omega_a * f1); set('si-zeta2', s.xi2 * 100); set('si-slip', s.mu * N);
            $('si-normal').value = s.fe === 1 ? '' : shown(N);
            set('si-from', num('nd-from') * f1); set('si-to', num('nd-to') * f1);
            set('sim-at', num('sim-at') * f1);
            set('des-xi2', num('des-xi2') * 100); set('inv-xi2', num('inv-xi2') * 100);
            const k1 = m1 * (2 * Math.PI * f1) ** 2;
            set('inv-max', num('inv-ya') * (N / k1) * 1000);
        } else {
            const m = model();
            if (m.errors.length) return;
            for (const k of ND) set('nd-' + k, m.sys[k]);
            set('nd-from', m.range.from); set('nd-to', m.range.to);
            set('sim-at', num('sim-at') / f1);
            set('des-xi2', num('des-xi2') / 100); set('inv-xi2', num('inv-xi2') / 100);
            set('inv-ya', num('inv-max') / 1000 / m.scale.xs);
        }
    }
    function switchUnits() {
        const toSI = si();
        /* the radio has already flipped: read the old unit's inputs */
        $('units-si').checked = !toSI; $('units-nd').checked = toSI;
        const old = model();
        const wasFresh = cardNames.filter((n) => fresh[n] != null && fresh[n] === keys[n](old));
        convertUnits(toSI);
        $('units-si').checked = toSI; $('units-nd').checked = !toSI;
        setUnits();
        clearErrors(document);
        const m = model();
        /* The converted inputs are the same system: re-draw every card in
         * the new units and keep it fresh; what was stale stays stale. */
        for (const part of ['response', 'sim', 'designs', 'compare', 'robust']) {
            const st = state[part];
            if (st && st.model && wasFresh.includes(part)) st.model = m;
        }
        if (state.designs && wasFresh.includes('designs')) state.designs.model = m;
        renderResponse(); renderSim(); renderDesigns(); renderCompare(); renderRobust();
        if (state.designs && wasFresh.includes('designs')) drawDesigns();
        for (const n of wasFresh) fresh[n] = keys[n](m);
        markStale();
        saveUrl();
    }

    /* SI: k and c derived from the natural frequencies and damping ratios;
     * the two absorber mass inputs kept in step. */
    function updateDerived() {
        if (!si()) return;
        const m = model();
        if (m.errors.length) { $('si-derived').textContent = ''; return; }
        const p = m.physical;
        $('si-derived').textContent = `Derived: k1 = ${F.eng(p.k1, 'N/m')}, c1 = ${F.eng(p.c1, 'N s/m')}, ` +
            `k2 = ${F.eng(p.k2, 'N/m')}, c2 = ${F.eng(p.c2, 'N s/m')}, μ = ${F.eng(p.mu, '')} ` +
            `(N = ${F.eng(p.normal_force, 'N')}), r = ${F.eng(m.sys.r, '')}, ωa = ${F.eng(m.sys.omega_a, '')}.`;
    }
    function syncMass(changed) {
        const m1 = F.parseNumber($('si-m1').value);
        if (!Number.isFinite(m1)) return;
        if (changed === 'si-m2') {
            const m2 = F.parseNumber($('si-m2').value);
            if (Number.isFinite(m2)) $('si-ratio').value = shown(m2 / m1 * 100);
        } else {
            const ratio = F.parseNumber($('si-ratio').value);
            if (Number.isFinite(ratio)) $('si-m2').value = shown(ratio / 100 * m1);
        }
    }

    /* ---- the URL holds the view ---------------------------------------- */

    function saveUrl() {
        const q = new URLSearchParams();
        if (si()) q.set('units', 'si');
        for (const el of document.querySelectorAll('aside input[name]:not([type=radio]), aside select')) {
            if (el.type === 'checkbox') {
                if (el.checked !== el.defaultChecked) q.set(el.name, el.checked ? '1' : '0');
                continue;
            }
            const changed = el.tagName === 'SELECT' ? el.value !== el.options[0].value : el.value !== el.defaultValue;
            if (changed) q.set(el.name, el.value);
        }
        if (state.atUser) q.set('at', $('sim-at').value);
        if (state.designs) q.set('table', state.designs.kind);
        const s = q.toString();
        history.replaceState(null, '', s ? '?' + s : location.pathname);
    }

    function loadUrl() {
        const q = new URLSearchParams(location.search);
        if (q.get('units') === 'si') $('units-si').checked = true;
        if (q.get('log') === '1') q.set('logy', '1');
        for (const [k, v] of q) {
            const el = document.querySelector(`aside [name="${CSS.escape(k)}"]:not([type=radio])`);
            if (!el) continue;
            if (el.type === 'checkbox') el.checked = v === '1';
            else el.value = v;
        }
        if (q.has('at')) { $('sim-at').value = q.get('at'); state.atUser = true; }
        setUnits();
        return q;
    }

    /* ---- wiring -------------------------------------------------------- */

    async function start() {
        const q = loadUrl();
        fetch('/openapi.json').then((r) => r.json()).then((o) => { state.version = o.info.version; }).catch(() => {});
        $('system-form').addEventListener('submit', (e) => { e.preventDefault(); compute(); });
        $('sim-form').addEventListener('submit', (e) => { e.preventDefault(); state.atUser = true; simulate(); });
        $('design-form').addEventListener('submit', (e) => { e.preventDefault(); runDesign('design'); });
        $('inverse-form').addEventListener('submit', (e) => { e.preventDefault(); runDesign('inverse'); });
        for (const kind of ['design', 'inverse'])
            $('cancel-' + kind).addEventListener('click', () => { if (designRun[kind]) designRun[kind].abort(); });
        for (const r of document.querySelectorAll('[name=units]')) r.addEventListener('change', switchUnits);
        $('des-robust').addEventListener('change', () => { setRobust(); markStale(); });
        for (const id of ['si-m1', 'si-m2', 'si-ratio']) $(id).addEventListener('input', () => syncMass(id));
        /* (a unit switch converts first, then marks: switchUnits) */
        const edited = (handler) => (e) => { if (e.target.name !== 'units') handler(); };
        document.querySelector('aside').addEventListener('input', edited(() => { updateDerived(); markStale(); }));
        document.querySelector('aside').addEventListener('change', edited(markStale));
        $('sim-at').addEventListener('input', markStale);
        $('logy').addEventListener('change', () => {
            for (const name of ['response', 'designs', 'compare']) if (drawn[name]) draw(name, drawn[name].x, drawn[name].series, drawn[name].data, drawn[name].extra);
            saveUrl();
        });
        $('accel').addEventListener('change', () => { renderResponse(); renderSim(); saveUrl(); });
        $('csv').addEventListener('click', csv);
        $('designs-csv').addEventListener('click', designsCsv);
        $('compare-csv').addEventListener('click', compareCsv);
        $('exact-check').addEventListener('click', exactCheck);
        $('widen').addEventListener('click', widen);
        $('pin-current').addEventListener('click', () => {
            const m = model();
            if (!m.errors.length && ND.every((k) => typeof m.sys[k] === 'number')) pin('current system', Object.assign({}, m.sys), null);
        });
        $('compare-clear').addEventListener('click', () => { state.pins = []; drawCompare(); });
        $('print').addEventListener('click', () => { buildReport(); window.print(); });
        window.addEventListener('beforeprint', buildReport);
        for (const b of document.querySelectorAll('button.png')) b.addEventListener('click', () => png(b.dataset.plot));
        for (const b of document.querySelectorAll('button.as-table')) {
            b.setAttribute('aria-controls', 'table-' + b.dataset.plot);
            b.addEventListener('click', () => {
                const box = $('table-' + b.dataset.plot);
                box.hidden = !box.hidden;
                b.setAttribute('aria-expanded', String(!box.hidden));
                renderDataTable(b.dataset.plot);
            });
        }
        for (const name of cardNames)
            $('card-' + name).querySelector('.refresh').addEventListener('click', () => refreshers[name]());
        /* Plots follow their card's width. */
        const resize = new ResizeObserver(() => {
            for (const [name, u] of Object.entries(plots)) {
                const w = plotWidth($('plot-' + name));
                if (Math.abs(w - u.width) > 1) u.setSize({width: w, height: plotHeight()});
            }
        });
        resize.observe(document.querySelector('main'));
        await compute();
        const table = q.get('table');
        if (table === 'design' || table === 'inverse') await runDesign(table);
        document.body.dataset.ready = 'true';
    }

    window.ftmdPlots = plots; /* for the browser tests: tick labels, sizes */
    document.addEventListener('DOMContentLoaded', start);
})();
