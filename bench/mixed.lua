-- wrk: cycle through the requests of the Lua file named by REQUESTS_FILE (written by load.py)
-- and count the answers by status; print the counts and the latency percentiles when done.
local threads = {}

function setup(thread)
   table.insert(threads, thread)
end

function init(args)
   dofile(os.getenv("REQUESTS_FILE"))
   prepared = {}
   for i, r in ipairs(REQUESTS) do
      local headers = {}
      if r.body then headers["Content-Type"] = r.type end
      prepared[i] = wrk.format(r.method, r.path, headers, r.body)
   end
   index = math.random(#prepared) - 1
   counts = {}
end

function request()
   index = index % #prepared + 1
   return prepared[index]
end

function response(status, headers, body)
   local key = tostring(status)
   counts[key] = (counts[key] or 0) + 1
end

function done(summary, latency, requests)
   for _, thread in ipairs(threads) do
      for status, n in pairs(thread:get("counts")) do
         io.write(string.format("status %s %d\n", status, n))
      end
   end
   for _, p in ipairs({50, 90, 99, 99.9}) do
      io.write(string.format("latency p%g %.2f ms\n", p, latency:percentile(p) / 1000))
   end
   local e = summary.errors
   io.write(string.format("errors connect %d read %d write %d timeout %d\n",
                          e.connect, e.read, e.write, e.timeout))
   io.write(string.format("total %d requests in %.1f s\n", summary.requests, summary.duration / 1e6))
end
