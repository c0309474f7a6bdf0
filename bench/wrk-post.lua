-- wrk: POST /response with the body of $FTMD_BENCH_BODY, the same every time
-- (after the first request every answer comes from the server's cache).
wrk.method = "POST"
wrk.body = os.getenv("FTMD_BENCH_BODY")
wrk.headers["Content-Type"] = "application/json"
