-- wrk: POST /response with the body of $FTMD_BENCH_BODY, its "mu" changed in
-- every request (0.3 + n·1e-9, n counting per wrk thread from a random start),
-- so that no answer can come from the cache.
local body = os.getenv("FTMD_BENCH_BODY")
local n = math.random(1, 1e6) * 1e4
request = function()
    n = n + 1
    local b = body:gsub('"mu":[0-9.]+', string.format('"mu":%.12f', 0.3 + n * 1e-9))
    return wrk.format("POST", nil, {["Content-Type"] = "application/json"}, b)
end
