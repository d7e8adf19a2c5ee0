,roblžm: "<seed>"
pN4YAML15ParserExcobust"
opt:mizer: "LN_BOBYQA"
bapt"
optimi:er: "e: 1
