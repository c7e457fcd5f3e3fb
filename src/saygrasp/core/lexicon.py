"""Word lists for English and Mandarin commands.

Everything here is data: colour words mapped to canonical English colour
names, size words, spatial relation phrases, ordinals, superlatives, action
verbs and fillers. The parsers look words up here; object nouns come from the
object library (``grounding.py``), never from this file.
"""

from __future__ import annotations

# Canonical colour names are the English ones perception understands.
COLOURS_EN: dict[str, str] = {
    "red": "red", "crimson": "red", "scarlet": "red", "reddish": "red",
    "green": "green", "greenish": "green", "lime-green": "green",
    "blue": "blue", "navy": "blue", "bluish": "blue", "turquoise": "blue",
    "yellow": "yellow", "golden": "yellow", "yellowish": "yellow",
    "orange": "orange",
    "purple": "purple", "violet": "purple", "lilac": "purple",
    "pink": "pink", "magenta": "pink",
    "white": "white",
    "black": "black",
    "grey": "grey", "gray": "grey", "silver": "grey",
    "brown": "brown", "beige": "brown", "tan": "brown", "khaki": "brown",
    "teal": "blue", "cyan": "blue", "azure": "blue", "maroon": "red", "burgundy": "red",
    "olive": "green", "emerald": "green", "cream": "white", "ivory": "white", "gold": "yellow",
}

# Several objects at once: the robot takes one at a time, so these ask back.
QUANTITY_EN = frozenset({"two", "three", "four", "five", "both", "all", "every", "several", "many", "multiple"})
QUANTITY_ZH = ("两个", "两只", "两根", "三个", "几个", "所有", "全部", "这些", "那些", "每个", "都")
CARDINALS_EN: dict[str, int] = {"one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "1": 1, "2": 2, "3": 3, "4": 4, "5": 5, "6": 6}

# A clause without an action that uses one of these is talk, not a command.
STATEMENT_WORDS_EN = frozenset({"what", "where", "which", "who", "why", "how", "when", "is", "are", "was", "were",
                                "see", "look", "love", "like", "hate", "think", "know", "have", "has", "eat", "find", "does", "do",
                                "looking", "searching", "wondering", "am"})
STATEMENT_ZH = ("吗", "哪", "什么", "爱吃", "喜欢", "是不是", "有没有", "怎么", "为什么")
# Corrections: the object said after these replaces the one before.
CORRECTION_EN = frozenset({"no", "wait", "oops", "rather", "instead", "mean", "i", "not", "that", "scratch"})

COLOURS_ZH: dict[str, str] = {
    "红色": "red", "红": "red", "大红": "red", "红红的": "red",
    "绿色": "green", "绿": "green",
    "蓝色": "blue", "蓝": "blue", "深蓝色": "blue", "浅蓝色": "blue",
    "黄色": "yellow", "黄": "yellow", "金色": "yellow",
    "橙色": "orange", "橘色": "orange", "橘黄色": "orange", "橙": "orange",
    "紫色": "purple", "紫": "purple",
    "粉色": "pink", "粉红色": "pink", "粉红": "pink",
    "白色": "white", "白": "white",
    "黑色": "black", "黑": "black",
    "灰色": "grey", "灰": "grey", "银色": "grey",
    "棕色": "brown", "褐色": "brown", "咖啡色": "brown",
}

SIZES_EN: dict[str, str] = {
    "big": "big", "large": "big", "huge": "big", "giant": "big", "bigger": "big", "larger": "big",
    "small": "small", "little": "small", "tiny": "small", "mini": "small", "smaller": "small",
    "tall": "tall", "taller": "tall",
    "short": "short", "shorter": "short",
    "long": "long", "longer": "long",
}

SIZES_ZH: dict[str, str] = {
    "大": "big", "大号": "big", "大大的": "big", "较大": "big", "大一点": "big",
    "小": "small", "小号": "small", "小小的": "small", "较小": "small", "小一点": "small",
    "高": "tall", "矮": "short", "长": "long",
}

# Comparatives used as selectors ("the bigger one") mean the superlative
# among the candidates.
SUPERLATIVES_EN: dict[str, str] = {
    "biggest": "biggest", "largest": "biggest", "bigger": "biggest", "larger": "biggest",
    "smallest": "smallest", "tiniest": "smallest", "littlest": "smallest", "smaller": "smallest",
    "tallest": "tallest", "taller": "tallest", "highest": "tallest",
    "shortest": "shortest", "lowest": "shortest",
    "longest": "longest", "longer": "longest",
    "leftmost": "leftmost", "left-most": "leftmost",
    "rightmost": "rightmost", "right-most": "rightmost",
    "frontmost": "frontmost", "front": "frontmost",
    "backmost": "backmost", "rearmost": "backmost", "back": "backmost", "rear": "backmost",
    "nearest": "nearest", "closest": "nearest",
    "farthest": "farthest", "furthest": "farthest",
    "left": "leftmost", "right": "rightmost",
}

# The superlative of counting from a side: "the first from the right" is the rightmost (perception
# ranks an ordinal by its side's superlative; the slot check takes the two as one).
SIDE_SUPERLATIVES: dict[str, str] = {"left": "leftmost", "right": "rightmost", "front": "frontmost", "back": "backmost"}

# Mandarin superlatives, written after 最 (or as the whole token).
SUPERLATIVES_ZH: dict[str, str] = {
    "大": "biggest", "小": "smallest", "高": "tallest", "矮": "shortest", "长": "longest",
    "左": "leftmost", "左边": "leftmost", "左侧": "leftmost", "左面": "leftmost",
    "右": "rightmost", "右边": "rightmost", "右侧": "rightmost", "右面": "rightmost",
    "前": "frontmost", "前面": "frontmost", "前边": "frontmost",
    "后": "backmost", "后面": "backmost", "后边": "backmost", "里面": "backmost",
    "近": "nearest", "远": "farthest",
}

ORDINALS_EN: dict[str, int] = {
    "first": 1, "1st": 1, "second": 2, "2nd": 2, "third": 3, "3rd": 3,
    "fourth": 4, "4th": 4, "fifth": 5, "5th": 5, "sixth": 6, "6th": 6,
    "seventh": 7, "7th": 7, "eighth": 8, "8th": 8, "ninth": 9, "9th": 9, "tenth": 10, "10th": 10,
}

ZH_NUMBERS: dict[str, int] = {
    "一": 1, "二": 2, "两": 2, "三": 3, "四": 4, "五": 5, "六": 6, "七": 7, "八": 8, "九": 9, "十": 10,
}

# Direction words for ordinals ("from the left") and for relations.
DIRECTIONS_EN: dict[str, str] = {"left": "left", "right": "right", "front": "front", "back": "back"}

# Relation phrases (English), longest first when matched. Values are
# RelationKind. "between" takes two references.
RELATIONS_EN: dict[tuple[str, ...], str] = {
    ("to", "the", "left", "of"): "left_of", ("on", "the", "left", "of"): "left_of",
    ("on", "the", "left", "side", "of"): "left_of", ("to", "the", "left", "side", "of"): "left_of",
    ("at", "the", "left", "of"): "left_of", ("left", "of"): "left_of",
    ("to", "the", "right", "of"): "right_of", ("on", "the", "right", "of"): "right_of",
    ("on", "the", "right", "side", "of"): "right_of", ("to", "the", "right", "side", "of"): "right_of",
    ("at", "the", "right", "of"): "right_of", ("right", "of"): "right_of",
    ("in", "front", "of"): "in_front_of", ("just", "in", "front", "of"): "in_front_of",
    ("right", "in", "front", "of"): "in_front_of",
    # "front of" alone has no other reading: its "in" was heard as "and" / "an" ("on the table and front of me").
    ("front", "of"): "in_front_of",
    ("behind",): "behind", ("in", "back", "of"): "behind", ("at", "the", "back", "of"): "behind",
    ("right", "behind"): "behind", ("just", "behind"): "behind",
    ("next", "to"): "near", ("right", "next", "to"): "near", ("beside",): "near", ("besides",): "near",
    ("near",): "near", ("nearby",): "near", ("close", "to"): "near", ("by",): "near",
    ("alongside",): "near", ("near", "to"): "near", ("closest", "to"): "near", ("nearest", "to"): "near",
    ("on", "top", "of"): "on", ("on",): "on", ("onto",): "on", ("atop",): "on", ("upon",): "on",
    ("in",): "on", ("into",): "on", ("inside",): "on", ("inside", "of"): "on", ("within",): "on",
    ("between",): "between", ("in", "between"): "between", ("in", "the", "middle", "of"): "between",
    ("to",): "near", ("towards",): "near", ("toward",): "near", ("at",): "near",
}

# Words that mean "the table", which is the workspace, never a target.
LOCATIONS_EN = frozenset({"table", "tabletop", "desk", "counter", "workspace", "surface", "floor"})
LOCATIONS_ZH = frozenset({"桌子", "桌面", "桌", "台子", "桌上", "台面", "地上"})

# Heads that mean "any object" ("the one closest to me").
WILDCARD_HEADS_EN = frozenset({"one", "ones", "thing", "things", "object", "objects", "item", "items", "something",
                               "whatever", "anything", "everything"})
WILDCARD_HEADS_ZH = frozenset({"那个", "这个", "一个", "东西", "那个东西", "这个东西", "物体", "那一个", "这一个"})

# Shape classes of an object seen without a model (perception.shape describes them), and the words
# that say them. A word may allow several classes ("round": a ball or a can).
SHAPES = ("box", "cylinder", "sphere", "flat", "irregular")
SHAPE_WORDS_EN: dict[str, tuple[str, ...]] = {
    "box": ("box",), "boxy": ("box",), "cube": ("box",), "cubic": ("box",), "square": ("box",),
    "rectangular": ("box",), "box-shaped": ("box",), "cuboid": ("box",),
    "cylinder": ("cylinder",), "cylindrical": ("cylinder",), "tube": ("cylinder",), "tubular": ("cylinder",),
    "sphere": ("sphere",), "spherical": ("sphere",), "ball-shaped": ("sphere",),
    "round": ("sphere", "cylinder"), "rounded": ("sphere", "cylinder"),
    "flat": ("flat",), "thin": ("flat",), "disc": ("flat",), "disk": ("flat",), "slab": ("flat",),
    "irregular": ("irregular",), "odd-shaped": ("irregular",), "lumpy": ("irregular",), "odd": ("irregular",),
}
SHAPE_WORDS_ZH: dict[str, tuple[str, ...]] = {
    "方形": ("box",), "方的": ("box",), "方块": ("box",), "长方形": ("box",), "立方体": ("box",),
    "圆柱": ("cylinder",), "圆柱形": ("cylinder",), "圆筒": ("cylinder",), "筒": ("cylinder",),
    "球形": ("sphere",), "球状": ("sphere",), "圆球": ("sphere",),
    "圆的": ("sphere", "cylinder"), "圆形": ("sphere", "cylinder"), "圆": ("sphere", "cylinder"),
    "扁的": ("flat",), "扁平": ("flat",), "扁": ("flat",), "平的": ("flat",),
    "不规则": ("irregular",), "奇形怪状": ("irregular",),
}

# Speaker self-reference.
SPEAKER_EN = frozenset({"me", "myself", "us", "here"})

# Action phrases (English), matched at the start of a verb phrase, longest first.
ACTIONS_EN: dict[tuple[str, ...], str] = {
    ("give", "me"): "give", ("hand", "me"): "give", ("pass", "me"): "give", ("bring", "me"): "give",
    ("get", "me"): "give", ("fetch", "me"): "give", ("grab", "me"): "give", ("toss", "me"): "give",
    ("i", "want"): "give", ("i", "would", "like"): "give", ("i", "need"): "give", ("i", "would", "love"): "give",
    ("can", "i", "have"): "give", ("could", "i", "have"): "give", ("may", "i", "have"): "give",
    ("can", "i", "get"): "give", ("could", "i", "get"): "give", ("let", "me", "have"): "give",
    ("give",): "give", ("hand",): "give", ("pass",): "give", ("bring",): "give", ("deliver",): "give",
    ("put",): "place", ("place",): "place", ("set",): "place", ("move",): "place", ("drop",): "place",
    ("lay",): "place", ("stack",): "place", ("position",): "place", ("relocate",): "place",
    ("transfer",): "place", ("shift",): "place", ("slide",): "place", ("leave",): "place",
    ("pick",): "pick", ("grab",): "pick", ("grasp",): "pick", ("take",): "pick", ("lift",): "pick",
    ("get",): "pick", ("fetch",): "pick", ("hold",): "pick", ("collect",): "pick",
    ("retrieve",): "pick", ("raise",): "pick", ("seize",): "pick", ("snatch",): "pick",
    ("select",): "pick", ("choose",): "pick", ("grip",): "pick",
}
ACTION_VERBS_EN = frozenset(w for phrase in ACTIONS_EN for w in phrase[:1]) - {"i", "can", "could", "may", "let"}

# Fillers and politeness removed before parsing (multi-word first).
FILLERS_EN: tuple[tuple[str, ...], ...] = tuple(
    sorted(
        (tuple(p.split()) for p in (
            "um", "umm", "uh", "uhh", "er", "erm", "hmm", "ah", "oh", "okay", "ok", "so", "well",
            "hey", "robot", "hey robot", "yo", "hi", "hello", "please", "kindly", "just", "now", "right now", "then",
            "could you", "can you", "would you", "will you", "would you mind", "could you please",
            "i would like you to", "i want you to", "i need you to", "go ahead and", "be so kind as to",
            "be a dear and", "thanks", "thank you", "if you could", "if you can",
            "if you would", "real quick", "quickly", "carefully", "gently", "you know", "like",
            "actually", "alright", "all right", "let us", "try to", "help me", "i guess", "i think",
            "do me a favour and", "do me a favor and", "would you be able to", "are you able to",
            "mind", "maybe", "perhaps", "yeah", "yes", "basically", "sorry",
        )),
        key=len, reverse=True,
    )
)

# Words that end a noun phrase or never belong to one.
STOPWORDS_EN = frozenset("""
a an the this that these those my your his her its our their some any each every
i you he she it we they me him us them myself yourself
is am are was were be been being do does did have has had will would shall should can could may might must
and or but so then if because while with without of from for to at by in on onto into over under up down out
off about as than too very really quite also there here where what which who whom whose how why when
not no nor only own same such both all most more less few other another
love like hate want need see look think know say said eat ate feel find found tell told make made keep let
today weather nice good great bad hot cold warm big small is
looking searching wondering trying going am hoping wish
""".split())

# Stop words that carry meaning (verbs, adjectives): everything else in
# STOPWORDS_EN is a function word (article, pronoun, preposition, conjunction,
# auxiliary, adverb), the only words that may stand before "the" / "it" in a
# clause without a verb. A content word there is a verb ("close it").
_CONTENT_STOPWORDS_EN = frozenset("""
love like hate want need see look think know say said eat ate feel find found tell told make made keep let
today weather nice good great bad hot cold warm big small looking searching wondering trying going hoping wish
""".split())
FUNCTION_WORDS_EN = STOPWORDS_EN - _CONTENT_STOPWORDS_EN

# Nouns that name a shade of the colour after them ("lemon yellow", "sky blue").
SHADES_EN = frozenset({
    "lemon", "lime", "sky", "sea", "ocean", "forest", "grass", "olive", "mint", "cherry", "blood", "brick",
    "fire", "ruby", "royal", "baby", "jet", "snow", "pitch",
})

# Verb particles: "pick up", "turn over", "push away".
PARTICLES_EN = frozenset({"up", "down", "out", "over", "away", "off", "around"})

# Words that end a noun phrase because a modifier or clause follows.
NP_BOUNDARY_EN = frozenset({
    "that", "which", "who", "from", "or", "and", "to", "on", "in", "into", "onto", "at", "by", "near",
    "next", "beside", "besides", "behind", "between", "left", "right", "closest", "nearest", "farthest",
    "furthest", "farther", "further", "for", "with", "please", "sitting", "lying", "located", "placed", "standing", "over",
    "inside", "atop", "upon", "close", "alongside", "toward", "towards", "most", "here", "there",
    "up", "down", "so", "then", "of", "the", "a", "an", "it", "them", "me", "counting", "nearby",
    "within", "either", "number",
})


DETERMINERS_EN = frozenset({"the", "a", "an", "this", "that", "these", "those", "my", "your", "some", "any", "one", "of", "either"})

PRONOUNS_EN = frozenset({"it", "them", "that", "this"})

# Words in another language that the English parser would otherwise mistake
# for unknown nouns. Used only to say "this looks like French/German/...".
FOREIGN_MARKERS: dict[str, frozenset[str]] = {
    "French": frozenset("le la les un une des du de et ou est prends prenez donne donnez moi mets mettez pomme rouge bleu vert jaune tasse gauche droite s'il vous plaît plait avec sur dans".split()),
    "German": frozenset("der die das ein eine einen dem den und oder ist nimm nehmen gib mir bitte apfel rote roten blaue tasse links rechts neben auf hinter vor zwischen mit".split()),
    "Spanish": frozenset("el la los las un una y o es toma dame pon manzana roja rojo azul taza izquierda derecha por favor encima sobre con".split()),
    "Italian": frozenset("il lo gli una prendi dammi metti mela rossa tazza sinistra destra per favore sul".split()),
}

# ---------------------------------------------------------------- Mandarin

# Fillers and politeness (removed as whole tokens / token runs).
FILLERS_ZH = frozenset({
    "嗯", "呃", "啊", "额", "唔", "哦", "哎", "喂", "那么", "请", "请你", "麻烦", "麻烦你", "能不能", "能否",
    "可以", "可不可以", "你", "您", "一下", "吧", "呢", "吗", "好吗", "好不好", "行吗", "谢谢", "谢谢你",
    "机器人", "就", "再", "然后", "帮忙", "好的", "快", "快点", "赶紧", "轻轻", "地",
    "帮", "帮我", "我们", "先", "立刻", "马上", "现在",
})

# Action words. Order matters only in the parser.
GIVE_ZH = ("递给我", "拿给我", "交给我", "送给我", "给我拿", "给我递", "给我", "我要", "我想要", "我需要", "我想", "我得要", "带给我", "拿来", "递过来", "拿过来")
PLACE_ZH = ("放在", "放到", "放进", "放入", "放至", "放上", "摆在", "摆到", "挪到", "移到", "移动到", "搬到", "搁在", "搁到", "放回", "放下", "放", "摆", "挪", "移动")
PICK_ZH = ("拿起来", "拿起", "捡起来", "捡起", "抓起来", "抓起", "抓住", "举起", "拾起", "夹起", "取出", "拿走", "拿", "抓", "捡", "取", "夹", "握住", "提起")

# Direction words after a reference object ("马克杯左边").
RELATIONS_ZH: dict[str, str] = {
    "左边": "left_of", "左侧": "left_of", "左面": "left_of", "左": "left_of", "左方": "left_of", "左手边": "left_of",
    "右边": "right_of", "右侧": "right_of", "右面": "right_of", "右": "right_of", "右方": "right_of", "右手边": "right_of",
    "前面": "in_front_of", "前边": "in_front_of", "前方": "in_front_of", "前": "in_front_of", "面前": "in_front_of", "跟前": "in_front_of",
    "后面": "behind", "后边": "behind", "后方": "behind", "后": "behind", "背后": "behind",
    "旁边": "near", "边上": "near", "附近": "near", "旁": "near", "隔壁": "near", "身边": "near", "边": "near", "这边": "near", "这里": "near", "那边": "near",
    "上面": "on", "上边": "on", "上": "on", "上方": "on", "里": "on", "里面": "on", "里边": "on", "中": "on", "内": "on", "顶上": "on",
    "中间": "between", "之间": "between", "当中": "between",
}

# Ordinal direction words ("从左边数第二个", "左起第二个").
DIRECTIONS_ZH: dict[str, str] = {
    "左": "left", "左边": "left", "左侧": "left", "左面": "left", "右": "right", "右边": "right",
    "右侧": "right", "右面": "right", "前": "front", "前面": "front", "前边": "front",
    "后": "back", "后面": "back", "后边": "back",
}
# Whole tokens that say where counting starts ("左起第二个"); the recogniser's correction uses them too.
COUNT_FROM_ZH = {"从左往右": "left", "从右往左": "right", "从前往后": "front", "从后往前": "back",
                 "左起": "left", "右起": "right", "从左数": "left", "从右数": "right"}

CONJ_AND_ZH = frozenset({"和", "跟", "与", "及", "同"})
CONJ_OR_ZH = frozenset({"或", "或者", "还是", "要么"})
DETERMINER_ZH = frozenset({"那个", "这个", "一个", "那", "这", "一", "那只", "这只", "一只", "那根", "这根", "一根", "某个", "那支", "这支", "一支", "那瓶", "这瓶", "一瓶", "那本", "一本", "那块", "一块", "那把", "一把", "这把", "那颗", "一颗", "一部", "那部"})
SPEAKER_ZH = frozenset({"我", "我的", "我这", "我这儿", "我这里", "我这边"})

# Clause separators for rambling text.
CLAUSE_WORDS_ZH = ("但是", "可是", "不过", "所以", "然后", "因为", "而且", "并且")

# The noun of an elliptic phrase ("the red one", "the one next to the mug", "左边的那个"): it stands for
# a noun said elsewhere (the command's own target, the question it answers, the command before it).
ELLIPTIC_HEADS = frozenset({"one", "ones", "那个", "这个", "一个", "那一个", "这一个", "个"})
