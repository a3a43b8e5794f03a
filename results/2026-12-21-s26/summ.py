import json, sys
for f in sys.argv[1:]:
    d = json.load(open(f))
    print(f, round(d['success_rate'] * d['episodes']), "/", d['episodes'], "flow", round(d['mean_final_flow_m'], 4),
          "unreach", d['unreachable'], "falls", d['falls'])
