"""Paired comparison of two eval JSONs over the same episodes: python paired.py A.json B.json"""
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
ea, eb = a["per_episode"], b["per_episode"]
assert [e["object"] for e in ea] == [e["object"] for e in eb], "different episodes"
gained = [i for i, (x, y) in enumerate(zip(ea, eb, strict=True)) if y["success"] and not x["success"]]
lost = [i for i, (x, y) in enumerate(zip(ea, eb, strict=True)) if x["success"] and not y["success"]]
print(f"A {sum(e['success'] for e in ea)}  B {sum(e['success'] for e in eb)}  gained {gained}  lost {lost}")
for i in gained + lost:
    print(i, ea[i]["object"], round(ea[i]["final_flow_m"], 3), "->", round(eb[i]["final_flow_m"], 3))
