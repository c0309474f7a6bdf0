/* ftmd design page: forms -> POST to this server's JSON API -> uPlot charts.
 * Plain JS, no framework and no build step: the page is small, and every
 * file it loads is embedded in ftmd-server.  uPlot was chosen because it is
 * one 50 kB file with no dependencies, draws thousands of points on a canvas
 * quickly, and has hover read-outs (its legend), zoom and click hooks built in.
 * All validation is the API's: values are sent as typed, and a refusal is
 * shown next to the input its JSON Pointer (`field`) names. */
'use strict';
(function () {
    const $ = (id) => document.getElementById(id);
    const ND = ['r', 'omega_a', 'xi1', 'xi2', 'mu', 'fe'];
    const SI = ['m1', 'k1', 'c1', 'm2', 'k2', 'c2', 'mu', 'normal_force', 'force'];
    const COLORS = {
        stick: '#1f5fbf', slip: '#d9480f', none: '#777', y2: '#2b8a3e',
        mu: '#7048e8', er: '#1f5fbf', mm: '#d9480f', target: '#c92a2a',
    };
    const plots = {};         /* uPlot instances by name */
    const state = {           /* what the page currently shows */
        response: null,       /* last /response answer */
        at: null,             /* frequency of the time history, in the form's unit */
        table: null,          /* 'design' or 'inverse': what the table shows */
    };

    const si = () => $('units-si').checked;

    /* A typed value: a finite number as a number; anything else is sent as
     * the text itself so that the API names what is wrong with it; an empty
     * input is left out (the API then uses its default or says it is
     * required). */
    function value(id) {
        const s = $(id).value.trim();
        if (s === '') return undefined;
        const n = Number(s);
        return Number.isFinite(n) ? n : s;
    }
    function pick(prefix, names) {
        const o = {};
        for (const n of names) {
            const v = value(prefix + n);
            if (v !== undefined) o[n] = v;
        }
        return o;
    }
    function systemPart() {
        return si() ? {physical: pick('si-', SI)} : {system: pick('nd-', ND)};
    }
    function rangePart() {
        const unit = si() ? 'si-' : 'nd-';
        const range = {from: value(unit + 'from'), to: value(unit + 'to'),
                       points: value('points')};
        return si() ? {frequency_hz: range} : {omega: range};
    }

    class Problem extends Error {
        constructor(p) {
            super(p.detail || p.title || 'request refused');
            this.problem = p;
        }
    }
    async function post(endpoint, body) {
        const res = await fetch('/' + endpoint, {
            method: 'POST', headers: {'Content-Type': 'application/json'},
            body: JSON.stringify(body),
        });
        let json = null;
        try { json = await res.json(); } catch (e) { /* not JSON: below */ }
        if (!res.ok || !json)
            throw new Problem(json || {title: 'HTTP ' + res.status});
        return json;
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
    function showError(err, scopes, fallback, prefix) {
        const p = err.problem || {detail: String(err.message || err)};
        const text = (prefix || '') + (p.detail || p.title);
        const input = p.field ? inputFor(p.field, scopes) : null;
        if (!input) {
            fallback.textContent = text + (p.field ? ' (' + p.field + ')' : '');
            return;
        }
        const msg = document.createElement('span');
        msg.className = 'field-error';
        msg.id = input.id + '-error';
        msg.setAttribute('role', 'alert');
        msg.textContent = text;
        const old = document.getElementById(msg.id);
        if (old) { old.textContent += '; ' + text; return; }
        input.setAttribute('aria-invalid', 'true');
        input.setAttribute('aria-describedby', msg.id);
        input.closest('.field').appendChild(msg);
    }

    /* ---- plots --------------------------------------------------------- */

    const fmt = (v) => (v == null ? '–' : Number(v.toPrecision(5)).toString());

    function plotWidth(el) { return Math.max(280, el.clientWidth); }
    function plotHeight() { return window.innerWidth < 600 ? 240 : 300; }

    /* Replaces the plot NAME in its container with new series and data. */
    const drawn = {}; /* the arguments of each plot's last draw */
    function draw(name, xLabel, yLabel, series, data, extra) {
        drawn[name] = [xLabel, yLabel, series, data, extra];
        const el = $('plot-' + name);
        if (plots[name]) plots[name].destroy();
        const yScale = {};
        if (AMPLITUDE_PLOTS.includes(name) && $('logy').checked) yScale.distr = 3;
        else if (extra && extra.yMax) yScale.range = (u, min, max) => [Math.min(0, min), Math.min(max, extra.yMax)];
        const opts = Object.assign({
            width: plotWidth(el), height: plotHeight(),
            scales: {x: {time: false}, y: yScale},
            axes: [{label: xLabel}, {label: yLabel, size: 60}],
            series: [{label: xLabel, value: (u, v) => fmt(v)}].concat(series.map((s) => Object.assign({
                width: 2, value: (u, v) => fmt(v), spanGaps: false,
            }, s))),
            legend: {live: true},
        }, extra && extra.hooks ? {hooks: extra.hooks} : {});
        plots[name] = new uPlot(opts, data, el);
        el.dataset.version = String(Number(el.dataset.version || 0) + 1); /* for tests */
        return plots[name];
    }

    /* Plots whose y axis the "logarithmic" box switches. */
    const AMPLITUDE_PLOTS = ['response', 'designs'];
    function redrawAmplitudes() {
        for (const name of AMPLITUDE_PLOTS) if (drawn[name]) draw(name, ...drawn[name]);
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

    /* The arrays of an answer in the unit the form shows: SI answers carry
     * frequency_hz, x1, x2; the rest is scaled by x_s = N/k1. */
    function curves(a) {
        if (!a.physical) {
            return {x: a.omega, y1: a.y1, y2: a.y2, y1u: a.y1_uncontrolled,
                    xLabel: 'ω (nondimensional)', yUnit: '|Y|', si: false};
        }
        const xs = a.physical.normal_force / a.physical.k1;
        return {x: a.frequency_hz, y1: a.x1, y2: a.x2,
                y1u: a.y1_uncontrolled.map((v) => (v == null ? null : v * xs)),
                xLabel: 'f (Hz)', yUnit: 'amplitude (m)', si: true};
    }

    /* A click (not the end of a drag-to-zoom) on the response plot
     * simulates at the frequency under the cursor. */
    function onClickAt(u) {
        let down = null;
        u.over.addEventListener('mousedown', (e) => { down = e.clientX; });
        u.over.addEventListener('click', (e) => {
            if (down === null || Math.abs(e.clientX - down) > 3) return;
            const at = u.posToVal(e.clientX - u.over.getBoundingClientRect().left, 'x');
            $('sim-at').value = Number(at.toPrecision(6));
            simulate();
        });
    }

    function drawResponse(a) {
        const c = curves(a);
        const split = splitByRegime(c.y1, a.regime);
        /* Drawn in this order: the primary's curves on top. */
        const u = draw('response', c.xLabel, c.yUnit, [
            {label: (c.si ? 'x2' : '|Y2|') + ' absorber', stroke: COLORS.y2, width: 1},
            {label: (c.si ? 'x1' : '|Y1|') + ' without FTMD', stroke: COLORS.none, dash: [6, 4]},
            {label: (c.si ? 'x1' : '|Y1|') + ' with FTMD, stick', stroke: COLORS.stick},
            {label: (c.si ? 'x1' : '|Y1|') + ' with FTMD, slip', stroke: COLORS.slip},
        ], [c.x, c.y2, c.y1u, split.stick, split.slip], {
            hooks: {ready: [onClickAt]},
        });
        u.over.style.cursor = 'crosshair';
        const pk = a.peak;
        $('peak').textContent = c.si
            ? `Peak x1 = ${fmt(pk.x1)} m at f = ${fmt(pk.frequency_hz)} Hz (|Y1| = ${fmt(pk.y1)} at ω = ${fmt(pk.omega)}).`
            : `Peak |Y1| = ${fmt(pk.y1)} at ω = ${fmt(pk.omega)}.`;

        const mu = a.system.mu;
        const lim = splitByRegime(a.mu_limit, a.regime);
        draw('mulim', c.xLabel, 'μ', [
            {label: 'μ (chosen)', stroke: COLORS.mu, dash: [6, 4]},
            {label: 'μlim, stick', stroke: COLORS.stick},
            {label: 'μlim, slip', stroke: COLORS.slip},
        ], [c.x, c.x.map(() => mu), lim.stick, lim.slip]);
    }

    function drawSim(a) {
        const t = a.time_s || a.t, y1 = a.x1 || a.y1, y2 = a.x2 || a.y2;
        const split = splitByRegime(y1, a.regime);
        const unit = a.time_s ? 'm' : '';
        draw('sim', a.time_s ? 't (s)' : 'τ = ω1 t', a.time_s ? 'displacement (m)' : 'y', [
            {label: a.time_s ? 'x2' : 'y2', stroke: COLORS.y2, width: 1},
            {label: (a.time_s ? 'x1' : 'y1') + ' stick', stroke: COLORS.stick},
            {label: (a.time_s ? 'x1' : 'y1') + ' slip', stroke: COLORS.slip},
        ], [t, y2, split.stick, split.slip]);
        const st = a.steady;
        const amp1 = a.time_s ? st.x1 : st.y1, amp2 = a.time_s ? st.x2 : st.y2;
        $('sim-readout').textContent =
            `Steady amplitudes ${fmt(amp1)} ${unit} (primary), ${fmt(amp2)} ${unit} (absorber); ` +
            `${st.regime} in the last period; ${a.events.stick} stick and ${a.events.slip} slip ` +
            `events; ${st.converged ? 'converged' : 'NOT converged'} after ${st.periods} periods.`;
    }

    /* ---- actions ------------------------------------------------------- */

    const systemScopes = () => [$('system-form')];
    function setStatus(text) { $('status').textContent = text; }

    async function compute() {
        clearErrors($('system-form'));
        setStatus('Computing…');
        const body = Object.assign(systemPart(), rangePart(), {method: $('method').value});
        try {
            const a = await post('response', body);
            state.response = a;
            drawResponse(a);
            const notes = [];
            if (a.ambiguous) notes.push(`${a.ambiguous.length} frequencies with two slip roots (check with time domain)`);
            if (a.converged && a.converged.includes(false)) notes.push('some frequencies did not converge');
            setStatus(`${a.omega.length} points, ${a.method} method.` + (notes.length ? ' ' + notes.join('; ') + '.' : ''));
            saveUrl();
            return a;
        } catch (e) {
            setStatus('Refused: see the marked field. The plots still show the last computation.');
            showError(e, systemScopes(), $('system-error'));
            return null;
        }
    }

    async function simulate() {
        clearErrors($('sim-form'));
        const at = value('sim-at');
        const body = Object.assign(systemPart(), si() ? {frequency_hz: at} : {omega: at});
        try {
            drawSim(await post('simulate', body));
            state.at = at;
            saveUrl();
        } catch (e) {
            showError(e, [$('sim-form'), $('system-form')], $('sim-error'));
        }
    }

    /* The request of a design problem, from the system form and the panel. */
    function designBody(kind, criterion) {
        const xi2 = value(kind === 'design' ? 'des-xi2' : 'inv-xi2');
        const body = {criterion};
        if (criterion === 'minmax' && xi2 !== undefined) body.xi2 = xi2;
        if (si()) {
            const names = kind === 'design'
                ? ['m1', 'k1', 'c1', 'm2', 'normal_force', 'force']
                : ['m1', 'k1', 'c1', 'normal_force', 'force'];
            body.physical = pick('si-', names);
            if (kind === 'inverse') {
                const d = value('inv-max_displacement');
                if (d !== undefined) body.physical.max_displacement = d;
            }
        } else {
            Object.assign(body, pick('nd-', kind === 'design' ? ['r', 'fe', 'xi1'] : ['fe', 'xi1']));
            if (kind === 'inverse') {
                const ya = value('inv-ya');
                if (ya !== undefined) body.ya = ya;
            }
        }
        return body;
    }

    const CRITERIA = [['equal-resonance', 'equal resonance'], ['minmax', 'min-max']];

    async function runDesign(kind) {
        const form = $(kind + '-form');
        clearErrors(form);
        clearErrors($('system-form'));
        const results = await Promise.all(CRITERIA.map(async ([criterion, name]) => {
            try {
                return {criterion, name, answer: await post(kind === 'design' ? 'design' : 'inverse-design',
                                                            designBody(kind, criterion))};
            } catch (e) {
                showError(e, [form, $('system-form')], $(kind + '-error'), name + ': ');
                return {criterion, name, error: e.message};
            }
        }));
        state.table = kind;
        renderTable(kind, results);
        await drawDesigns(kind, results);
        saveUrl();
    }

    /* The system form's values with a design applied. */
    function designedSystem(d) {
        if (si()) {
            const p = pick('si-', SI);
            Object.assign(p, {k2: d.k2, c2: d.c2, mu: d.mu});
            if (d.m2 !== undefined) p.m2 = d.m2;
            return {physical: p};
        }
        const s = pick('nd-', ND);
        Object.assign(s, {omega_a: d.omega_a, mu: d.mu, xi2: d.xi2});
        if (d.r !== undefined) s.r = d.r;
        return {system: s};
    }

    function applyDesign(d) {
        const set = (id, v) => { $(id).value = String(v); };
        if (si()) {
            set('si-k2', d.k2); set('si-c2', d.c2); set('si-mu', d.mu);
            if (d.m2 !== undefined) set('si-m2', d.m2);
        } else {
            set('nd-omega_a', d.omega_a); set('nd-mu', d.mu); set('nd-xi2', d.xi2);
            if (d.r !== undefined) set('nd-r', d.r);
        }
        compute().then(() => $('h-response').scrollIntoView());
    }

    function renderTable(kind, results) {
        const table = $('design-table');
        const siMode = si();
        /* The same order as the cells below. */
        const cols = ['criterion', 'r', 'ωa', 'μ', 'ξ2'];
        if (siMode && kind === 'inverse') cols.push('m2 (kg)');
        if (siMode) cols.push('k2 (N/m)', 'c2 (N s/m)');
        cols.push(siMode ? 'peak at f (Hz)' : 'peak at ω', siMode ? 'achieved peak x1 (m)' : 'achieved peak |Y1|',
                  kind === 'inverse' ? (siMode ? 'target x1 (m)' : 'target ya')
                                     : (siMode ? 'without FTMD (m)' : 'without FTMD |Y1|'),
                  'load into the response');
        table.tHead.innerHTML = '<tr>' + cols.map((c) => `<th scope="col">${c}</th>`).join('') + '</tr>';
        table.caption.textContent = kind === 'design'
            ? 'Optimum designs for the structure above' : 'Smallest absorbers that meet the target';
        const body = table.tBodies[0];
        body.innerHTML = '';
        for (const res of results) {
            const tr = body.insertRow();
            const th = document.createElement('th');
            th.scope = 'row';
            th.textContent = res.name;
            tr.appendChild(th);
            const d = res.answer;
            if (!d) {
                const td = tr.insertCell();
                td.colSpan = cols.length - 1;
                td.className = 'error';
                td.textContent = res.error;
                continue;
            }
            const xs = siMode ? d.physical.normal_force / d.physical.k1 : 1;
            const target = kind === 'inverse'
                ? (siMode ? d.physical.max_displacement : d.ya)
                : (d.y1_uncontrolled_peak == null ? null : d.y1_uncontrolled_peak * xs);
            const cells = [d.r, d.omega_a, d.mu, d.xi2];
            if (siMode) {
                if (kind === 'inverse') cells.push(d.m2);
                cells.push(d.k2, d.c2);
            }
            cells.push(siMode ? d.peak.frequency_hz : d.peak.omega, siMode ? d.peak.x1 : d.peak.y1);
            for (const v of cells) tr.insertCell().textContent = fmt(v);
            tr.insertCell().textContent = target == null ? 'unbounded' : fmt(target);
            /* The paper's criterion designs for the stuck amplitude; the
             * slipping peak can exceed the target (docs/physics.md §5). */
            const achieved = tr.cells[tr.cells.length - 2];
            if (kind === 'inverse' && achieved.textContent !== fmt(target) &&
                (siMode ? d.peak.x1 : d.peak.y1) > target) {
                achieved.classList.add('over');
                achieved.title = 'above the target: the slipping peak exceeds the stuck amplitude designed for';
                achieved.textContent += ' ▲';
            }
            const btn = document.createElement('button');
            btn.type = 'button';
            btn.className = 'apply';
            btn.textContent = 'Apply';
            btn.setAttribute('aria-label', 'Apply the ' + res.name + ' design to the response');
            btn.addEventListener('click', () => applyDesign(d));
            tr.insertCell().appendChild(btn);
        }
    }

    /* Overlay of the designs' |Y1| on the response form's frequencies. */
    async function drawDesigns(kind, results) {
        const ok = results.filter((r) => r.answer);
        if (!ok.length) return;
        try {
            const answers = await Promise.all(ok.map((r) => post('response', Object.assign(
                designedSystem(r.answer), rangePart(), {method: 'equivalent'}))));
            const cs = answers.map(curves);
            const series = ok.map((r, i) => ({
                label: r.name, stroke: r.criterion === 'minmax' ? COLORS.mm : COLORS.er}));
            const data = [cs[0].x].concat(cs.map((c) => c.y1));
            if (kind === 'design') {
                series.push({label: 'without FTMD', stroke: COLORS.none, dash: [6, 4]});
                data.push(cs[0].y1u);
            } else {
                const target = si() ? ok[0].answer.physical.max_displacement : ok[0].answer.ya;
                series.push({label: 'target', stroke: COLORS.target, dash: [2, 3]});
                data.push(cs[0].x.map(() => target));
            }
            /* Without the absorber the peak is ~1/(2 ξ1) times higher: cut
             * the axis above the designs' peaks so that they can be told apart. */
            const peaks = ok.map((r) => (si() ? r.answer.peak.x1 : r.answer.peak.y1));
            draw('designs', cs[0].xLabel, cs[0].si ? 'x1 (m)' : '|Y1|', series, data,
                 {yMax: 2 * Math.max(...peaks)});
        } catch (e) {
            showError(e, [$('system-form')], $(kind + '-error'));
        }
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

    /* The current curves, numbers as the API gave them (shortest round-trip
     * form of each double), empty where the API said null (unbounded). */
    function csv() {
        const a = state.response;
        if (!a) return;
        const cols = [['omega', a.omega]];
        if (a.frequency_hz) cols.push(['frequency_hz', a.frequency_hz]);
        cols.push(['y1', a.y1], ['y2', a.y2], ['y1_uncontrolled', a.y1_uncontrolled],
                  ['mu_limit', a.mu_limit], ['regime', a.regime]);
        if (a.x1) cols.push(['x1', a.x1], ['x2', a.x2]);
        const lines = [cols.map((c) => c[0]).join(',')];
        for (let i = 0; i < a.omega.length; i++)
            lines.push(cols.map((c) => (c[1][i] == null ? '' : String(c[1][i]))).join(','));
        download('ftmd-response.csv', new Blob([lines.join('\n') + '\n'], {type: 'text/csv'}));
    }

    function png(name) {
        const u = plots[name];
        if (!u) return;
        const src = u.ctx.canvas;
        const title = document.querySelector(`#plot-${name}`).closest('section').querySelector('h2').textContent;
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
        u.series.slice(1).forEach((s, i) => {
            g.fillStyle = s._stroke || '#000';
            g.fillText('— ' + legend[i], x, c.height - pad * 0.3);
            x += g.measureText('— ' + legend[i]).width + 20;
        });
        c.toBlob((b) => download(`ftmd-${name}.png`, b), 'image/png');
    }

    /* ---- the URL holds the view ---------------------------------------- */

    function saveUrl() {
        const q = new URLSearchParams();
        if (si()) q.set('units', 'si');
        if ($('logy').checked) q.set('log', '1');
        for (const el of document.querySelectorAll('aside input[name]:not([type=radio]):not([type=checkbox]), aside select')) {
            const changed = el.tagName === 'SELECT' ? el.value !== el.options[0].value
                                                    : el.value !== el.defaultValue;
            if (changed) q.set(el.name, el.value);
        }
        if (state.at != null) q.set('at', String(state.at));
        if (state.table) q.set('table', state.table);
        const s = q.toString();
        history.replaceState(null, '', s ? '?' + s : location.pathname);
    }

    function loadUrl() {
        const q = new URLSearchParams(location.search);
        if (q.get('units') === 'si') $('units-si').checked = true;
        $('logy').checked = q.has('log');
        setUnits();
        for (const [k, v] of q) {
            const el = document.querySelector(`aside [name="${CSS.escape(k)}"]:not([type=radio])`);
            if (el) el.value = v;
        }
        if (q.has('at')) $('sim-at').value = q.get('at');
        return q;
    }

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
    }

    /* ---- wiring -------------------------------------------------------- */

    async function start() {
        const q = loadUrl();
        $('system-form').addEventListener('submit', async (e) => {
            e.preventDefault();
            if (await compute() && !plots.sim) await firstSimulation(); /* the first load was refused */
        });
        $('sim-form').addEventListener('submit', (e) => { e.preventDefault(); simulate(); });
        $('design-form').addEventListener('submit', (e) => { e.preventDefault(); runDesign('design'); });
        $('inverse-form').addEventListener('submit', (e) => { e.preventDefault(); runDesign('inverse'); });
        for (const r of document.querySelectorAll('[name=units]')) {
            r.addEventListener('change', () => {
                setUnits();
                state.at = null;
                $('sim-at').value = '';
                compute().then(firstSimulation);
            });
        }
        $('logy').addEventListener('change', () => { redrawAmplitudes(); saveUrl(); });
        $('csv').addEventListener('click', csv);
        for (const b of document.querySelectorAll('button.png'))
            b.addEventListener('click', () => png(b.dataset.plot));
        let width = window.innerWidth;
        window.addEventListener('resize', () => {
            if (window.innerWidth === width) return;
            width = window.innerWidth;
            for (const [name, u] of Object.entries(plots)) {
                u.setSize({width: plotWidth($('plot-' + name)), height: plotHeight()});
            }
        });
        await compute();
        await firstSimulation();
        const table = q.get('table');
        if (table === 'design' || table === 'inverse') await runDesign(table);
        document.body.dataset.ready = 'true';
    }

    /* Without a chosen frequency the time history starts at the peak. */
    async function firstSimulation() {
        const a = state.response;
        if (!a) return;
        if ($('sim-at').value.trim() === '') {
            const at = a.physical ? a.peak.frequency_hz : a.peak.omega;
            $('sim-at').value = Number(at.toPrecision(6));
            await simulate();
            state.at = null; /* the default, not worth a URL parameter */
            saveUrl();
        } else {
            await simulate();
        }
    }

    document.addEventListener('DOMContentLoaded', start);
})();
