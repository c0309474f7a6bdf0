-- wrk: valid POST requests to every endpoint, in a fixed mix.  Half of them
-- differ in every request (a parameter moves by n·1e-9, n counting per wrk
-- thread from a random start), so they are computed and fill the server's
-- answer cache up to its bound; the other half repeat and are cache hits.
-- done() prints one line for bench/load/run.sh:
--   ftmd-load: requests N non2xx N errors N p50_ms X p90_ms X p99_ms X max_ms X
local sys = '"system":{"r":0.1,"omega_a":0.95,"xi1":0.01,"xi2":0.01,"mu":%s,"fe":1}'
-- {path, body with one %s for the moving parameter}
local mix = {
    {"/response", "{" .. sys .. ',"omega":{"from":0.5,"to":1.5,"points":201}}'},
    {"/limit-friction", "{" .. sys .. ',"omega":[0.8,0.9,1.0,1.1]}'},
    {"/design", '{"r":%s,"fe":1,"xi1":0.01}'},
    {"/inverse-design", '{"fe":1,"ya":%s,"xi1":0.01}'},
    {"/simulate", "{" .. sys .. ',"omega":0.9,"periods":50,"record_periods":1,"samples_per_period":16}'},
    {"/response", '{"physical":{"m1":1,"k1":1,"c1":0.02,"m2":0.1,"k2":0.09,"c2":0.002,"mu":%s,"normal_force":1,"force":1},"frequency_hz":[0.14,0.15,0.16]}'},
}
-- the moving parameter's base value in each body (all valid ranges)
local base = {0.3, 0.3, 0.1, 5, 0.3, 0.3}

local threads = {}
function setup(thread)
    table.insert(threads, thread)
end

local n, i
function init(args)
    math.randomseed(os.time() + math.random(1, 1e6))
    n = math.random(1, 1e6) * 1000
    i = 0
end

local headers = {["Content-Type"] = "application/json"}
function request()
    i = i + 1
    local k = (i % #mix) + 1
    local v = base[k]
    if i % 2 == 0 then -- a fresh request: computed, then cached
        n = n + 1
        v = v + n * 1e-9
    end
    return wrk.format("POST", mix[k][1], headers,
                      string.format(mix[k][2], string.format("%.12g", v)))
end

function done(summary, latency, requests)
    local e = summary.errors
    io.write(string.format(
        "ftmd-load: requests %d non2xx %d errors %d p50_ms %.3f p90_ms %.3f p99_ms %.3f max_ms %.3f\n",
        summary.requests, e.status, e.connect + e.read + e.write + e.timeout,
        latency:percentile(50) / 1000, latency:percentile(90) / 1000,
        latency:percentile(99) / 1000, latency.max / 1000))
end
